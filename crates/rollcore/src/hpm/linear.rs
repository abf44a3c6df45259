//! The linear operator of the homotopy and its exact solution on quasi-polynomials.
//!
//! ```text
//! L[y] = y'' + d1·y' + c1·y,      P(s) = s² + d1·s + c1 = (s - r1)(s - r2)
//! ```
//!
//! A particular solution of `L[y] = t^m·e^(st)` is found by undetermined coefficients: with
//! `y = e^(st)·q(t)`, `L[y] = e^(st)·(q'' + b·q' + P(s)·q)`, `b = 2s - r1 - r2`. When s is not a
//! root, q is a polynomial of degree m; at a simple root (resonance: undamped, or forced at the
//! natural frequency) it gains a factor t; at the double root of a critically damped operator,
//! t². The homogeneous part `A·e^(r1 t) + B·e^(r2 t)` (or `(A + B·t)·e^(r t)`) then meets the
//! initial conditions.

use super::qpoly::{C64, Exponents, Prune, QuasiPoly, Term};

/// `L[y] = y'' + d1·y' + c1·y` with its roots interned in an exponent table.
#[derive(Debug, Clone, Copy)]
pub struct LinearOperator {
    pub d1: f64,
    pub c1: f64,
    /// The roots r1, r2 of P (equal when critically damped).
    pub roots: [C64; 2],
    /// Their indices in the exponent table (equal when critically damped).
    pub root_index: [u32; 2],
}

/// A right-hand-side exponent s within `NEAR_RESONANCE·|r|` of a root r, but not equal to it, is
/// written `e^(st) = e^(rt)·Σ_k (δt)^k/k!`, δ = s - r, and solved as a resonance. Solved as it
/// stands, its particular solution would carry a coefficient of order 1/δ that cancels against
/// the homogeneous part: with d1 = 1e-9 and a cubic term, order 4 came out wrong by 1e5.
pub const NEAR_RESONANCE: f64 = 1e-3;

/// The Taylor sum above is cut where its remainder is below 1e-17 relative over this many
/// natural periods 2π/|r|, so a single-stage series stays exact that long (a multistage series
/// needs it only over one stage).
pub const NEAR_RESONANCE_PERIODS: f64 = 300.0;

/// At most this many Taylor terms (x = |δ|·span <= 2π·0.1 needs about 17).
const MAX_TAYLOR_TERMS: u32 = 40;

/// Below this relative discriminant |d1² - 4c1| / max(d1², 4c1) the operator is treated as
/// critically damped (roots closer than 1e-7 of their size): the double-root solution then
/// differs from the exact one by O(1e-14·t²), where the two nearly equal roots would cost
/// about seven digits in cancellation.
pub const CRITICAL_TOLERANCE: f64 = 1e-14;

impl LinearOperator {
    /// The operator, its roots entered in `exps` (the roots are the first entries).
    pub fn new(d1: f64, c1: f64, exps: &mut Exponents) -> Self {
        let disc = d1.mul_add(d1, -4.0 * c1);
        let size = (d1 * d1).max(4.0 * c1.abs()).max(f64::MIN_POSITIVE);
        let roots = if disc.abs() <= CRITICAL_TOLERANCE * size {
            let r = C64::new(-0.5 * d1, 0.0);
            [r, r]
        } else if disc > 0.0 {
            // The stable pair: q = -(d1 + sign(d1)·√disc)/2, r1 = q, r2 = c1/q.
            let sign = if d1 >= 0.0 { 1.0 } else { -1.0 };
            let q = -0.5 * (d1 + sign * disc.sqrt());
            [C64::new(q, 0.0), C64::new(c1 / q, 0.0)]
        } else {
            let w = 0.5 * (-disc).sqrt();
            [C64::new(-0.5 * d1, w), C64::new(-0.5 * d1, -w)]
        };
        let root_index = [exps.intern(roots[0]), exps.intern(roots[1])];
        let roots = [exps.value(root_index[0]), exps.value(root_index[1])];
        Self {
            d1,
            c1,
            roots,
            root_index,
        }
    }

    /// Whether the two roots are one (critically damped).
    #[must_use]
    pub fn is_critical(&self) -> bool {
        self.root_index[0] == self.root_index[1]
    }

    /// `rhs` with every near-resonant term (see [`NEAR_RESONANCE`]) rewritten on the root it
    /// nearly equals.
    fn resonance_form(&self, rhs: &QuasiPoly, exps: &Exponents) -> Vec<Term> {
        let mut out = Vec::with_capacity(rhs.len());
        for term in &rhs.terms {
            let s = exps.value(term.e);
            let near = (0..2).find(|&i| {
                let r = self.roots[i];
                term.e != self.root_index[i] && (s - r).norm() <= NEAR_RESONANCE * r.norm()
            });
            let Some(i) = near else {
                out.push(*term);
                continue;
            };
            let (r, e) = (self.roots[i], self.root_index[i]);
            let delta = s - r;
            let span = NEAR_RESONANCE_PERIODS * std::f64::consts::TAU / r.norm();
            let x = delta.norm() * span;
            // c·t^m·e^(st) = Σ_k c·δ^k/k!·t^(m+k)·e^(rt), until x^(k+1)/(k+1)! < 1e-17.
            let (mut coefficient, mut bound) = (term.c, 1.0);
            for k in 0..=MAX_TAYLOR_TERMS {
                out.push(Term {
                    c: coefficient,
                    m: term.m + k,
                    e,
                });
                bound *= x / f64::from(k + 1);
                if bound < 1e-17 {
                    break;
                }
                coefficient *= delta / f64::from(k + 1);
            }
        }
        out
    }

    /// A particular solution y of `L[y] = rhs`.
    #[must_use]
    pub fn particular(&self, rhs: &QuasiPoly, exps: &Exponents) -> QuasiPoly {
        let [r1, r2] = self.roots;
        let rhs_terms = self.resonance_form(rhs, exps);
        let mut terms = Vec::with_capacity(rhs_terms.len() * 2);
        let mut q = Vec::new();
        for term in &rhs_terms {
            let s = exps.value(term.e);
            let resonant = term.e == self.root_index[0] || term.e == self.root_index[1];
            let b = 2.0 * s - r1 - r2;
            let m = term.m as usize;
            q.clear();
            if !resonant {
                // c·q_k + b·(k+1)·q_(k+1) + (k+2)(k+1)·q_(k+2) = δ_km, from k = m down.
                let c = (s - r1) * (s - r2);
                q.resize(m + 3, C64::new(0.0, 0.0));
                for k in (0..=m).rev() {
                    let delta = if k == m { 1.0 } else { 0.0 };
                    let rest = b * (k as f64 + 1.0) * q[k + 1]
                        + (k as f64 + 2.0) * (k as f64 + 1.0) * q[k + 2];
                    q[k] = (C64::new(delta, 0.0) - rest) / c;
                }
                q.truncate(m + 1);
            } else if !self.is_critical() {
                // q = ∫w, (D + b)·w = t^m: b·w_k + (k+1)·w_(k+1) = δ_km.
                let b = if term.e == self.root_index[0] {
                    r1 - r2
                } else {
                    r2 - r1
                };
                let mut w = vec![C64::new(0.0, 0.0); m + 2];
                for k in (0..=m).rev() {
                    let delta = if k == m { 1.0 } else { 0.0 };
                    w[k] = (C64::new(delta, 0.0) - (k as f64 + 1.0) * w[k + 1]) / b;
                }
                q.resize(m + 2, C64::new(0.0, 0.0));
                for k in 0..=m {
                    q[k + 1] = w[k] / (k as f64 + 1.0);
                }
            } else {
                // q'' = t^m.
                q.resize(m + 3, C64::new(0.0, 0.0));
                q[m + 2] = C64::new(1.0 / ((m as f64 + 1.0) * (m as f64 + 2.0)), 0.0);
            }
            for (k, qk) in q.iter().enumerate() {
                if *qk != C64::new(0.0, 0.0) {
                    terms.push(Term {
                        c: term.c * qk,
                        m: k as u32,
                        e: term.e,
                    });
                }
            }
        }
        QuasiPoly::from_terms(terms, Prune::NONE)
    }

    /// The solution of `L[y] = rhs`, `y(0) = y0`, `y'(0) = v0`.
    #[must_use]
    pub fn solve(
        &self,
        rhs: &QuasiPoly,
        y0: f64,
        v0: f64,
        exps: &Exponents,
        prune: Prune,
    ) -> QuasiPoly {
        let p = self.particular(rhs, exps);
        let dy = C64::new(y0, 0.0) - p.at_zero();
        let dv = C64::new(v0, 0.0) - p.derivative(exps).at_zero();
        let [r1, r2] = self.roots;
        let [e1, e2] = self.root_index;
        let mut terms = p.terms;
        if self.is_critical() {
            // (A + B·t)·e^(rt): A = Δy, B = Δv - r·Δy.
            terms.push(Term { c: dy, m: 0, e: e1 });
            terms.push(Term {
                c: dv - r1 * dy,
                m: 1,
                e: e1,
            });
        } else {
            // A + B = Δy, r1·A + r2·B = Δv.
            let a = (dv - r2 * dy) / (r1 - r2);
            terms.push(Term { c: a, m: 0, e: e1 });
            terms.push(Term {
                c: dy - a,
                m: 0,
                e: e2,
            });
        }
        QuasiPoly::from_terms(terms, prune)
    }

    /// `L[y]` (for checks).
    #[must_use]
    pub fn apply(&self, y: &QuasiPoly, exps: &Exponents) -> QuasiPoly {
        let dy = y.derivative(exps);
        let ddy = dy.derivative(exps);
        QuasiPoly::linear_combination(
            &[
                (C64::new(1.0, 0.0), &ddy),
                (C64::new(self.d1, 0.0), &dy),
                (C64::new(self.c1, 0.0), y),
            ],
            Prune::NONE,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(d1: f64, c1: f64, s: C64, m: u32) {
        let mut exps = Exponents::new(1e-12);
        let op = LinearOperator::new(d1, c1, &mut exps);
        let e = exps.intern(s);
        let rhs = QuasiPoly::from_terms(
            vec![Term {
                c: C64::new(0.7, -0.2),
                m,
                e,
            }],
            Prune::NONE,
        );
        let y = op.solve(&rhs, 0.3, -0.4, &exps, Prune::NONE);
        let residual = QuasiPoly::linear_combination(
            &[
                (C64::new(1.0, 0.0), &op.apply(&y, &exps)),
                (C64::new(-1.0, 0.0), &rhs),
            ],
            Prune::NONE,
        );
        for t in [0.0, 0.5, 2.0, 5.0] {
            assert!(
                residual.eval(&exps, t).norm() < 1e-10,
                "d1={d1} c1={c1} s={s} m={m}"
            );
        }
        assert!((y.eval(&exps, 0.0) - C64::new(0.3, 0.0)).norm() < 1e-12);
        assert!((y.derivative(&exps).eval(&exps, 0.0) - C64::new(-0.4, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn every_kind_of_operator_and_resonance() {
        let under = LinearOperator::new(0.04, 0.3948, &mut Exponents::new(1e-12));
        for (d1, c1) in [(0.04, 0.3948), (0.0, 4.0), (3.0, 1.0), (2.0, 1.0)] {
            for m in [0, 2] {
                check(d1, c1, C64::new(-0.3, 1.1), m);
                check(d1, c1, C64::new(0.0, 0.0), m);
            }
        }
        // Resonance: the right-hand side at a root (undamped, simple, double).
        check(0.0, 4.0, C64::new(0.0, 2.0), 0);
        check(0.0, 4.0, C64::new(0.0, -2.0), 1);
        check(3.0, 1.0, C64::new(-0.5 * (3.0 - 5f64.sqrt()), 0.0), 1);
        check(2.0, 1.0, C64::new(-1.0, 0.0), 0);
        check(2.0, 1.0, C64::new(-1.0, 0.0), 2);
        check(0.04, 0.3948, under.roots[0], 1);
        // Near resonance: an exponent 1e-9 and 1e-5 away from a root, solved in Taylor form.
        let light = LinearOperator::new(1e-9, 1.0, &mut Exponents::new(1e-12));
        check(1e-9, 1.0, light.roots[0] - C64::new(1e-9, 0.0), 0);
        check(1e-9, 1.0, light.roots[1] + C64::new(0.0, 1e-5), 2);
    }

    #[test]
    fn critical_is_detected() {
        let mut exps = Exponents::new(1e-12);
        assert!(LinearOperator::new(2.0, 1.0, &mut exps).is_critical());
        assert!(!LinearOperator::new(2.0, 1.0 - 1e-9, &mut exps).is_critical());
    }
}
