//! Fast evaluation of a real quasi-polynomial at many times.
//!
//! ```text
//! q(τ) = Σ_g w_g·Re[e^(s_g τ)·P_g(τ)],   P_g(τ) = Σ_m c_(g,m)·τ^m
//! ```
//!
//! Terms are grouped by exponent and, since q is real, only exponents with Im s >= 0 are kept
//! (w = 2 for a conjugate pair, 1 for a real exponent). On a uniform run of times the
//! exponential follows the recurrence `e^(s(τ+dτ)) = e^(sτ)·e^(s·dτ)`, restarted every
//! [`BLOCK`] points so that rounding cannot accumulate. At scattered times, when every
//! exponent is `k·α0 + i·j·β0` with small integers k, j (as in an unforced HPM series, whose
//! exponents are sums of the roots), one real exponential and one sine-cosine per point give all
//! the groups by products (`e^(st) = (e^(α0 t))^k·(e^(iβ0 t))^j`); otherwise each group's
//! exponential is computed per point.

use super::qpoly::{C64, Exponents, QuasiPoly};

/// Points between restarts of the exponential recurrence (rounding grows as BLOCK/LANES·ε).
pub const BLOCK: usize = 1024;

/// Independent recurrences per group on a uniform run.
const LANES: usize = 8;

/// One exponent with its polynomial in τ.
#[derive(Debug, Clone)]
pub struct Group {
    pub s: C64,
    /// c_(`g,m)·w_g`, m = 0 .. degree.
    pub poly: Vec<C64>,
}

/// The largest multiple k or j of the lattice (powers are tabulated per point).
const LATTICE_MAX: usize = 64;

/// Exponents `s_g = k_g·α0 + i·j_g·β0`.
#[derive(Debug, Clone)]
struct Lattice {
    alpha0: f64,
    beta0: f64,
    kmax: usize,
    jmax: usize,
    multiples: Vec<(usize, usize)>,
}

impl Lattice {
    /// The smallest nonzero |part| as the unit, and every part an integer multiple of it
    /// (0 ..= `LATTICE_MAX`, to 1e-9), or None.
    fn multiples(parts: &[f64]) -> Option<(f64, Vec<usize>)> {
        let unit = parts
            .iter()
            .copied()
            .filter(|p| *p != 0.0)
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(1.0);
        let ks: Option<Vec<usize>> = parts
            .iter()
            .map(|p| {
                let r = p / unit;
                let k = r.round();
                ((r - k).abs() <= 1e-9 * r.abs().max(1.0)
                    && (0.0..=LATTICE_MAX as f64).contains(&k))
                .then_some(k as usize)
            })
            .collect();
        ks.map(|ks| (unit, ks))
    }

    fn new(groups: &[Group]) -> Option<Self> {
        if groups.len() < 3 {
            return None;
        }
        let re: Vec<f64> = groups.iter().map(|g| g.s.re).collect();
        let im: Vec<f64> = groups.iter().map(|g| g.s.im).collect();
        let (alpha0, ks) = Self::multiples(&re)?;
        let (beta0, js) = Self::multiples(&im)?;
        let multiples: Vec<(usize, usize)> = ks.into_iter().zip(js).collect();
        Some(Self {
            alpha0,
            beta0,
            kmax: multiples.iter().map(|m| m.0).max().unwrap_or(0),
            jmax: multiples.iter().map(|m| m.1).max().unwrap_or(0),
            multiples,
        })
    }
}

/// A real quasi-polynomial ready for evaluation.
#[derive(Debug, Clone, Default)]
pub struct Compiled {
    pub groups: Vec<Group>,
    lattice: Option<Lattice>,
}

impl Compiled {
    /// Groups `q`'s terms by exponent, keeping the upper half-plane.
    #[must_use]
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
                groups.push(Group {
                    s,
                    poly: Vec::new(),
                });
                current = Some(t.e);
            }
            let group = groups.last_mut().expect("pushed above");
            let m = t.m as usize;
            if group.poly.len() <= m {
                group.poly.resize(m + 1, C64::new(0.0, 0.0));
            }
            group.poly[m] += t.c * w;
        }
        let lattice = Lattice::new(&groups);
        Self { groups, lattice }
    }

    /// q(τ) through the lattice: powers of e^(α0 τ) and e^(iβ0 τ).
    fn at_lattice(&self, lattice: &Lattice, tau: f64) -> f64 {
        let mut decay = [1.0; LATTICE_MAX + 1];
        let mut turn = [C64::new(1.0, 0.0); LATTICE_MAX + 1];
        let e = (lattice.alpha0 * tau).exp();
        let (sin, cos) = (lattice.beta0 * tau).sin_cos();
        let z = C64::new(cos, sin);
        for k in 1..=lattice.kmax {
            decay[k] = decay[k - 1] * e;
        }
        for j in 1..=lattice.jmax {
            turn[j] = turn[j - 1] * z;
        }
        self.groups
            .iter()
            .zip(&lattice.multiples)
            .map(|(g, &(k, j))| decay[k] * (turn[j] * horner(&g.poly, tau)).re)
            .sum()
    }

    /// An upper bound of `Σ |c·τ^m·e^(s·τ)|` over the terms, for τ in [`lo`, `hi`]: the size of
    /// what the sum adds up, whose rounding is of order ε times it.
    #[must_use]
    pub fn magnitude(&self, lo: f64, hi: f64) -> f64 {
        let reach = lo.abs().max(hi.abs());
        self.groups
            .iter()
            .map(|g| {
                let growth = (g.s.re * lo).exp().max((g.s.re * hi).exp());
                let mut power = 1.0;
                let mut sum = 0.0;
                for c in &g.poly {
                    sum += c.norm() * power;
                    power *= reach;
                }
                sum * growth
            })
            .sum()
    }

    /// q(τ) at one point.
    #[must_use]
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
                None => match &self.lattice {
                    Some(lattice) => {
                        for (o, &tau) in ob.iter_mut().zip(tb) {
                            *o += self.at_lattice(lattice, tau);
                        }
                    }
                    None => {
                        for (o, &tau) in ob.iter_mut().zip(tb) {
                            *o += self.at(tau);
                        }
                    }
                },
            }
        }
    }

    fn add_uniform(&self, tau0: f64, dt: f64, out: &mut [f64]) {
        // LANES independent recurrences per group, each advancing by LANES steps: no chain of
        // dependent complex products, and a loop body that vectorises. Plain products, not
        // mul_add: without the FMA target feature mul_add is a slow library call.
        let whole = out.len() / LANES * LANES;
        let (body, tail) = out.split_at_mut(whole);
        for g in &self.groups {
            // Two exponentials per group and run: e^(s·τ0) and e^(s·dτ); the lanes and the
            // stride follow by products.
            let step = (g.s * dt).exp();
            let mut lanes = [(g.s * tau0).exp(); LANES];
            for k in 1..LANES {
                lanes[k] = lanes[k - 1] * step;
            }
            let stride = step.powu(LANES as u32);
            let (a, b) = (stride.re, stride.im);
            if g.poly.len() == 1 {
                let mut zr = [0.0; LANES];
                let mut zi = [0.0; LANES];
                for k in 0..LANES {
                    let z = lanes[k] * g.poly[0];
                    zr[k] = z.re;
                    zi[k] = z.im;
                }
                for chunk in body.chunks_exact_mut(LANES) {
                    for k in 0..LANES {
                        chunk[k] += zr[k];
                        let re = zr[k] * a - zi[k] * b;
                        zi[k] = zr[k] * b + zi[k] * a;
                        zr[k] = re;
                    }
                }
            } else {
                let mut z = lanes;
                for (j, chunk) in body.chunks_exact_mut(LANES).enumerate() {
                    for k in 0..LANES {
                        let tau = (j * LANES + k) as f64 * dt + tau0;
                        chunk[k] += (z[k] * horner(&g.poly, tau)).re;
                        z[k] *= stride;
                    }
                }
            }
        }
        for (k, o) in tail.iter_mut().enumerate() {
            *o += self.at((whole + k) as f64 * dt + tau0);
        }
    }
}

#[inline]
fn horner(poly: &[C64], tau: f64) -> C64 {
    poly.iter()
        .rev()
        .fold(C64::new(0.0, 0.0), |acc, c| acc * tau + c)
}

/// dt when `taus` is an arithmetic progression (to 1e-13 of its span), else None.
fn uniform_step(taus: &[f64]) -> Option<f64> {
    let n = taus.len();
    if n < 8 {
        return None;
    }
    let dt = (taus[n - 1] - taus[0]) / (n - 1) as f64;
    let tol = 1e-13
        * taus[0]
            .abs()
            .max(taus[n - 1].abs())
            .max(dt.abs() * n as f64);
    taus.iter()
        .enumerate()
        .all(|(i, &t)| (t - (i as f64).mul_add(dt, taus[0])).abs() <= tol)
        .then_some(dt)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hpm::qpoly::{Prune, Term};

    #[test]
    fn lattice_path_matches_direct_exponentials() {
        let mut exps = Exponents::new(1e-12);
        let (a, w) = (-0.02, 0.628);
        let mut terms = Vec::new();
        for (k, j, m) in [
            (1, 1, 0),
            (2, 0, 0),
            (2, 2, 0),
            (3, 1, 1),
            (5, 3, 0),
            (5, 5, 0),
        ] {
            let s = C64::new(f64::from(k) * a, f64::from(j) * w);
            let c = C64::new(0.1 * f64::from(k), -0.05 * f64::from(j));
            terms.push(Term {
                c,
                m,
                e: exps.intern(s),
            });
            terms.push(Term {
                c: c.conj(),
                m,
                e: exps.intern(s.conj()),
            });
        }
        let q = QuasiPoly::from_terms(terms, Prune::NONE);
        let compiled = Compiled::new(&q, &exps);
        let lattice = compiled.lattice.as_ref().expect("a lattice");
        assert_eq!((lattice.kmax, lattice.jmax), (5, 5));
        for t in [0.0, 0.7, 13.0, 99.5, 250.0] {
            let want = q.eval(&exps, t).re;
            let got = compiled.at_lattice(lattice, t);
            assert!(
                (got - want).abs() < 1e-13 * (1.0 + want.abs()),
                "t = {t}: {got} {want}"
            );
        }
    }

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
                Term {
                    c: a.conj(),
                    m: 0,
                    e: sc,
                },
                Term {
                    c: a * 0.1,
                    m: 2,
                    e: s,
                },
                Term {
                    c: a.conj() * 0.1,
                    m: 2,
                    e: sc,
                },
                Term {
                    c: C64::new(0.7, 0.0),
                    m: 1,
                    e: r,
                },
            ],
            Prune::NONE,
        );
        let compiled = Compiled::new(&q, &exps);
        assert_eq!(compiled.groups.len(), 2);
        assert!(compiled.lattice.is_none());
        let uniform: Vec<f64> = (0..1000).map(|i| f64::from(i) * 0.013).collect();
        let scattered: Vec<f64> = (0..1000)
            .map(|i| (f64::from(i) * 0.7).sin() * 9.0)
            .collect();
        for times in [uniform, scattered] {
            let mut out = vec![0.0; times.len()];
            compiled.add_to(&times, &mut out);
            for (o, &t) in out.iter().zip(&times) {
                let want = q.eval(&exps, t);
                assert!(want.im.abs() < 1e-12);
                assert!(
                    (o - want.re).abs() < 1e-12 * (1.0 + want.re.abs()),
                    "t = {t}"
                );
            }
        }
    }
}
