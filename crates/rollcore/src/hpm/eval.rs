//! Fast evaluation of a real quasi-polynomial at many times.
//!
//! ```text
//! q(τ) = Σ_g w_g·Re[e^(s_g τ)·P_g(τ)],   P_g(τ) = Σ_m c_(g,m)·τ^m
//! ```
//!
//! Terms are grouped by exponent and, since q is real, only exponents with Im s >= 0 are kept
//! (w = 2 for a conjugate pair, 1 for a real exponent). On a uniform run of times the
//! exponential follows the recurrence `e^(s(τ+dτ)) = e^(sτ)·e^(s·dτ)`, restarted every
//! [`BLOCK`] points so that rounding cannot accumulate; elsewhere it is computed per point.

use super::qpoly::{C64, Exponents, QuasiPoly};

/// Points between restarts of the exponential recurrence (rounding grows as BLOCK·ε).
pub const BLOCK: usize = 256;

/// One exponent with its polynomial in τ.
#[derive(Debug, Clone)]
pub struct Group {
    pub s: C64,
    /// c_(g,m)·w_g, m = 0 .. degree.
    pub poly: Vec<C64>,
}

/// A real quasi-polynomial ready for evaluation.
#[derive(Debug, Clone, Default)]
pub struct Compiled {
    pub groups: Vec<Group>,
}

impl Compiled {
    /// Groups `q`'s terms by exponent, keeping the upper half-plane.
    pub fn new(q: &QuasiPoly, exps: &Exponents) -> Self {
        let tol = exps.tol();
        let mut groups: Vec<Group> = Vec::new();
        let mut current: Option<u32> = None;
        for t in &q.terms {
            let s = exps.value(t.e);
            if s.im < -tol {
                continue;
            }
            let w = if s.im > tol { 2.0 } else { 1.0 };
            if current != Some(t.e) {
                groups.push(Group { s, poly: Vec::new() });
                current = Some(t.e);
            }
            let group = groups.last_mut().expect("pushed above");
            let m = t.m as usize;
            if group.poly.len() <= m {
                group.poly.resize(m + 1, C64::new(0.0, 0.0));
            }
            group.poly[m] += t.c * w;
        }
        Self { groups }
    }

    /// q(τ) at one point.
    pub fn at(&self, tau: f64) -> f64 {
        self.groups
            .iter()
            .map(|g| ((g.s * tau).exp() * horner(&g.poly, tau)).re)
            .sum()
    }

    /// `out[i] += q(taus[i])`.
    pub fn add_to(&self, taus: &[f64], out: &mut [f64]) {
        for (tb, ob) in taus.chunks(BLOCK).zip(out.chunks_mut(BLOCK)) {
            match uniform_step(tb) {
                Some(dt) => self.add_uniform(tb[0], dt, ob),
                None => {
                    for (o, &tau) in ob.iter_mut().zip(tb) {
                        *o += self.at(tau);
                    }
                }
            }
        }
    }

    fn add_uniform(&self, tau0: f64, dt: f64, out: &mut [f64]) {
        for g in &self.groups {
            let step = (g.s * dt).exp();
            let mut z = (g.s * tau0).exp();
            if g.poly.len() == 1 {
                let mut cz = z * g.poly[0];
                for o in out.iter_mut() {
                    *o += cz.re;
                    cz *= step;
                }
            } else {
                for (i, o) in out.iter_mut().enumerate() {
                    let tau = (i as f64).mul_add(dt, tau0);
                    *o += (z * horner(&g.poly, tau)).re;
                    z *= step;
                }
            }
        }
    }
}

#[inline]
fn horner(poly: &[C64], tau: f64) -> C64 {
    poly.iter().rev().fold(C64::new(0.0, 0.0), |acc, c| acc * tau + c)
}

/// dt when `taus` is an arithmetic progression (to 1e-13 of its span), else None.
fn uniform_step(taus: &[f64]) -> Option<f64> {
    let n = taus.len();
    if n < 8 {
        return None;
    }
    let dt = (taus[n - 1] - taus[0]) / (n - 1) as f64;
    let tol = 1e-13 * taus[0].abs().max(taus[n - 1].abs()).max(dt.abs() * n as f64);
    taus.iter()
        .enumerate()
        .all(|(i, &t)| (t - (i as f64).mul_add(dt, taus[0])).abs() <= tol)
        .then_some(dt)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hpm::qpoly::Term;

    #[test]
    fn uniform_and_direct_paths_agree_with_the_terms() {
        let mut exps = Exponents::new(1e-12);
        let s = exps.intern(C64::new(-0.05, 1.3));
        let sc = exps.intern(C64::new(-0.05, -1.3));
        let r = exps.intern(C64::new(-0.2, 0.0));
        let a = C64::new(0.4, -0.3);
        let q = QuasiPoly::from_terms(
            vec![
                Term { c: a, m: 0, e: s },
                Term { c: a.conj(), m: 0, e: sc },
                Term { c: a * 0.1, m: 2, e: s },
                Term { c: a.conj() * 0.1, m: 2, e: sc },
                Term { c: C64::new(0.7, 0.0), m: 1, e: r },
            ],
            0.0,
        );
        let compiled = Compiled::new(&q, &exps);
        assert_eq!(compiled.groups.len(), 2);
        let uniform: Vec<f64> = (0..1000).map(|i| i as f64 * 0.013).collect();
        let scattered: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.7).sin() * 9.0).collect();
        for times in [uniform, scattered] {
            let mut out = vec![0.0; times.len()];
            compiled.add_to(&times, &mut out);
            for (o, &t) in out.iter().zip(&times) {
                let want = q.eval(&exps, t);
                assert!(want.im.abs() < 1e-12);
                assert!((o - want.re).abs() < 1e-12 * (1.0 + want.re.abs()), "t = {t}");
            }
        }
    }
}
