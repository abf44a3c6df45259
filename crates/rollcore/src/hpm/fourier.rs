//! Fourier series that keep |v|·v quasi-polynomial.
//!
//! Around x0 the velocity is one damped sinusoid, `v0 = u·e^(r t) + ū·e^(r̄ t) = ρ(t)·cos θ(t)`
//! with `ρ = 2|u|·e^(Re r·t)` and `e^(iθ) = (u/|u|)·e^(i·Im r·t)`. Then
//!
//! ```text
//! |v0|·v0 = ρ²·|cos θ|·cos θ = ρ²·Σ_(k odd)  b_k·cos kθ,   b_k = -8·σ_k / (π·k·(k² - 4))
//! |v0|    = ρ ·|cos θ|       = ρ ·Σ_(k even) a_k·cos kθ,   a_0 = 2/π, a_k = 4·(-1)^(k/2+1) / (π·(k² - 1))
//! sign v0 =    sign cos θ    =    Σ_(k odd)  g_k·cos kθ,   g_k = 4·σ_k / (π·k)
//! ```
//!
//! with `σ_k = (-1)^((k-1)/2)`, each series truncated at the harmonic k = K. With
//! `V = v0 + W`, `W = p·v1 + p²·v2 + ...`, and the sign of V taken as that of v0,
//! `|V|·V = |v0|·v0 + 2|v0|·W + sign(v0)·W²` exactly, so every order needs only these three.

use super::qpoly::{C64, Exponents, Prune, QuasiPoly, Term};
use std::f64::consts::PI;

/// The default number of harmonics K. The coefficients of |cos θ|·cos θ fall as 8/(π k³), so the
/// truncation error of |v0|·v0 is about 1/(π K²) of ρ² (3e-4 at K = 31); with it Example 2
/// with physical damping, multistage h = 0.25 s, order 4, stays within 1e-5 of the exact decay.
pub const DEFAULT_HARMONICS: usize = 31;

/// The three series of a single sinusoid v0.
#[derive(Debug, Clone, Default)]
pub struct SinusoidSeries {
    /// |v0|·v0
    pub abs_times: QuasiPoly,
    /// |v0|
    pub abs: QuasiPoly,
    /// sign(v0)
    pub sign: QuasiPoly,
}

/// v0 as `u·e^(r t) + conj`: the coefficient u and the exponent r with Im r > 0, or None
/// when v0 is not one sinusoid (forced, over- or critically damped) and not zero.
#[must_use]
pub fn single_sinusoid(v0: &QuasiPoly, exps: &Exponents) -> Option<Option<(C64, C64)>> {
    if v0.is_empty() {
        return Some(None);
    }
    let tol = exps.tol();
    if v0.len() != 2 || v0.terms.iter().any(|t| t.m != 0) {
        return None;
    }
    let (a, b) = (v0.terms[0], v0.terms[1]);
    let (sa, sb) = (exps.value(a.e), exps.value(b.e));
    let conjugate =
        (sa - sb.conj()).norm() <= tol && (a.c - b.c.conj()).norm() <= 1e-12 * a.c.norm();
    if !conjugate || sa.im.abs() <= tol {
        return None;
    }
    Some(Some(if sa.im > 0.0 { (a.c, sa) } else { (b.c, sb) }))
}

/// The series of |v0|·v0, |v0| and sign(v0) with harmonics 1..=K, for `v0 = u·e^(r t) + conj`.
pub fn sinusoid_series(u: C64, r: C64, harmonics: usize, exps: &mut Exponents) -> SinusoidSeries {
    let rho = 2.0 * u.norm();
    if rho == 0.0 {
        return SinusoidSeries::default();
    }
    let z = u / u.norm();
    let (a, w) = (r.re, r.im);
    // cos kθ·e^(λt) = ½·(z^k·e^((λ + ikw)t) + conj)
    let mut cosines = |k: usize, lambda: f64, weight: f64, out: &mut Vec<Term>| {
        let zk = z.powu(k as u32) * (0.5 * weight);
        let s = C64::new(lambda, k as f64 * w);
        if k == 0 {
            out.push(Term {
                c: C64::new(weight, 0.0),
                m: 0,
                e: exps.intern(s),
            });
        } else {
            out.push(Term {
                c: zk,
                m: 0,
                e: exps.intern(s),
            });
            out.push(Term {
                c: zk.conj(),
                m: 0,
                e: exps.intern(s.conj()),
            });
        }
    };
    let (mut abs_times, mut abs, mut sign) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..=harmonics {
        let kf = k as f64;
        if k % 2 == 1 {
            let sigma = if (k / 2) % 2 == 0 { 1.0 } else { -1.0 };
            let b = -8.0 * sigma / (PI * kf * (kf * kf - 4.0));
            cosines(k, 2.0 * a, rho * rho * b, &mut abs_times);
            cosines(k, 0.0, 4.0 * sigma / (PI * kf), &mut sign);
        } else {
            let coef = if k == 0 {
                2.0 / PI
            } else {
                let s = if (k / 2) % 2 == 1 { 1.0 } else { -1.0 };
                4.0 * s / (PI * (kf * kf - 1.0))
            };
            cosines(k, a, rho * coef, &mut abs);
        }
    }
    SinusoidSeries {
        abs_times: QuasiPoly::from_terms(abs_times, Prune::NONE),
        abs: QuasiPoly::from_terms(abs, Prune::NONE),
        sign: QuasiPoly::from_terms(sign, Prune::NONE),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_converge_to_the_functions() {
        let mut exps = Exponents::new(1e-12);
        let r = C64::new(-0.1, 5.0);
        let u = C64::new(0.3, -0.4);
        let series = sinusoid_series(u, r, 201, &mut exps);
        for t in [0.05, 0.4, 1.3, 2.2] {
            let v = 2.0 * (u * (r * t).exp()).re;
            let got = |q: &QuasiPoly| q.eval(&exps, t).re;
            assert!((got(&series.abs_times) - v.abs() * v).abs() < 1e-6);
            assert!((got(&series.abs) - v.abs()).abs() < 1e-4);
            // sign converges as 1/K away from the zeros of v.
            if v.abs() > 0.1 {
                assert!((got(&series.sign) - v.signum()).abs() < 0.05, "t={t}");
            }
        }
    }
}
