//! Quasi-polynomials: finite sums of terms `c·t^m·e^(s·t)` with complex c and s.
//!
//! ```text
//! q(t) = Σ_k c_k · t^(m_k) · e^(s_k·t)
//! ```
//!
//! The set is closed under sums, products and derivatives, which is what lets the HPM series be
//! built exactly. Exponents are interned in an [`Exponents`] table: two exponents closer than a
//! relative tolerance are the same entry, so that terms of one exponent merge and a resonance
//! (an exponent equal to a root of the linear operator) is an index comparison.

use nalgebra::Complex;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Complex numbers of the algebra.
pub type C64 = Complex<f64>;

/// A multiply-rotate hasher for small integer keys (the idea of rustc's `FxHash`); the keys are
/// our own indices, so no protection against adversarial input is needed.
#[derive(Default, Clone, Copy)]
pub struct IndexHasher(u64);

impl Hasher for IndexHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u32(&mut self, n: u32) {
        self.write_u64(u64::from(n));
    }
    fn write_u64(&mut self, n: u64) {
        self.0 = (self.0.rotate_left(5) ^ n).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_i64(&mut self, n: i64) {
        self.write_u64(n as u64);
    }
}

/// A `HashMap` keyed by our indices.
pub type IndexMap<K, V> = HashMap<K, V, BuildHasherDefault<IndexHasher>>;

/// One term `c·t^m·e^(s·t)`, the exponent s given by its index in an [`Exponents`] table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Term {
    pub c: C64,
    pub m: u32,
    pub e: u32,
}

/// The exponents met while building one series, each stored once.
///
/// Two values closer than `tol` are one entry. The lookup grid has cells of `16·tol`, and a
/// value is compared with the entries of its cell and the eight neighbours, so that values
/// straddling a cell boundary still meet.
#[derive(Debug, Clone)]
pub struct Exponents {
    values: Vec<C64>,
    tol: f64,
    cell: f64,
    grid: IndexMap<(i64, i64), Vec<u32>>,
    sums: IndexMap<u64, u32>,
}

impl Exponents {
    /// An empty table merging exponents closer than `tol` (absolute, > 0).
    #[must_use]
    pub fn new(tol: f64) -> Self {
        Self {
            values: Vec::new(),
            tol,
            cell: 16.0 * tol,
            grid: IndexMap::default(),
            sums: IndexMap::default(),
        }
    }

    /// The merging tolerance.
    #[must_use]
    pub fn tol(&self) -> f64 {
        self.tol
    }

    /// The value of entry `e`.
    #[inline]
    #[must_use]
    pub fn value(&self, e: u32) -> C64 {
        self.values[e as usize]
    }

    /// Every value, by index.
    #[must_use]
    pub fn values(&self) -> &[C64] {
        &self.values
    }

    fn key(&self, s: C64) -> (i64, i64) {
        (
            (s.re / self.cell).floor() as i64,
            (s.im / self.cell).floor() as i64,
        )
    }

    /// The index of `s`: an existing entry within `tol`, or a new one.
    pub fn intern(&mut self, s: C64) -> u32 {
        let (kr, ki) = self.key(s);
        for dr in -1..=1 {
            for di in -1..=1 {
                if let Some(list) = self.grid.get(&(kr + dr, ki + di)) {
                    for &e in list {
                        if (self.values[e as usize] - s).norm() <= self.tol {
                            return e;
                        }
                    }
                }
            }
        }
        let e = self.values.len() as u32;
        self.values.push(s);
        self.grid.entry((kr, ki)).or_default().push(e);
        e
    }

    /// The index of `value(a) + value(b)` (cached).
    #[inline]
    pub fn sum(&mut self, a: u32, b: u32) -> u32 {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        let key = (u64::from(lo) << 32) | u64::from(hi);
        if let Some(&e) = self.sums.get(&key) {
            return e;
        }
        let e = self.intern(self.values[lo as usize] + self.values[hi as usize]);
        self.sums.insert(key, e);
        e
    }
}

/// Which terms a sum drops as below its rounding: `c·t^m·e^(s·t)` with
///
/// ```text
/// |c|·max(1, H)^m <= floor,   H the longest |t| the series is meant for (s)
/// ```
///
/// so that a secular term, small at t = 1 but grown by t^m over the horizon, is kept. Without
/// the weight a forced undamped series from x = 0.1 lost its t^8 terms of 1e-18 and was 3e-10
/// rad off at t = 10 s, where its truncation error is 4e-12.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prune {
    floor: f64,
    horizon: f64,
}

impl Prune {
    /// Drops only exact zeros.
    pub const NONE: Self = Self {
        floor: 0.0,
        horizon: 1.0,
    };

    /// Drops terms below `floor` (the coefficients' unit) over [-`horizon`, `horizon`] s.
    #[must_use]
    pub fn new(floor: f64, horizon: f64) -> Self {
        Self {
            floor,
            horizon: horizon.max(1.0),
        }
    }

    /// Whether `c·t^m·e^(s·t)` is kept. H^m may overflow to infinity: the term is then kept.
    #[must_use]
    pub fn keeps(self, c: C64, m: u32) -> bool {
        let weight = self.horizon.powi(i32::try_from(m).unwrap_or(i32::MAX));
        c.norm() * weight > self.floor
    }
}

/// `Σ c·t^m·e^(s·t)`, terms sorted by (exponent index, power) and merged.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct QuasiPoly {
    pub terms: Vec<Term>,
}

impl QuasiPoly {
    /// The zero function.
    #[must_use]
    pub fn zero() -> Self {
        Self::default()
    }

    /// Terms merged: equal (exponent, power) summed, sorted, and those `prune` drops dropped.
    #[must_use]
    pub fn from_terms(mut terms: Vec<Term>, prune: Prune) -> Self {
        terms.sort_unstable_by_key(|t| (t.e, t.m));
        let mut out: Vec<Term> = Vec::with_capacity(terms.len());
        for t in terms {
            match out.last_mut() {
                Some(last) if last.e == t.e && last.m == t.m => last.c += t.c,
                _ => out.push(t),
            }
        }
        out.retain(|t| prune.keeps(t.c, t.m));
        Self { terms: out }
    }

    fn from_map(map: IndexMap<u64, C64>, prune: Prune) -> Self {
        let mut terms: Vec<Term> = map
            .into_iter()
            .filter(|(key, c)| prune.keeps(*c, *key as u32))
            .map(|(key, c)| Term {
                c,
                e: (key >> 32) as u32,
                m: key as u32,
            })
            .collect();
        terms.sort_unstable_by_key(|t| (t.e, t.m));
        Self { terms }
    }

    #[must_use]
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// `Σ_i weight_i · q_i`, merged.
    #[must_use]
    pub fn linear_combination(parts: &[(C64, &QuasiPoly)], prune: Prune) -> Self {
        let mut terms = Vec::with_capacity(parts.iter().map(|(_, q)| q.len()).sum());
        for (w, q) in parts {
            if *w != C64::new(0.0, 0.0) {
                terms.extend(q.terms.iter().map(|t| Term { c: t.c * w, ..*t }));
            }
        }
        Self::from_terms(terms, prune)
    }

    /// `self + other`.
    #[must_use]
    pub fn add(&self, other: &QuasiPoly, prune: Prune) -> Self {
        let one = C64::new(1.0, 0.0);
        Self::linear_combination(&[(one, self), (one, other)], prune)
    }

    /// `w·self`.
    #[must_use]
    pub fn scale(&self, w: C64) -> Self {
        Self {
            terms: self
                .terms
                .iter()
                .map(|t| Term { c: t.c * w, ..*t })
                .collect(),
        }
    }

    /// `self·other`: `(a·t^m·e^(st))·(b·t^n·e^(rt)) = ab·t^(m+n)·e^((s+r)t)`, merged.
    #[must_use]
    pub fn mul(&self, other: &QuasiPoly, exps: &mut Exponents, prune: Prune) -> Self {
        let mut acc: IndexMap<u64, C64> = IndexMap::default();
        acc.reserve(self.len().max(other.len()) * 2);
        for a in &self.terms {
            for b in &other.terms {
                let e = exps.sum(a.e, b.e);
                let key = (u64::from(e) << 32) | u64::from(a.m + b.m);
                *acc.entry(key).or_insert(C64::new(0.0, 0.0)) += a.c * b.c;
            }
        }
        Self::from_map(acc, prune)
    }

    /// `d/dt`: `(c·t^m·e^(st))' = c·s·t^m·e^(st) + c·m·t^(m-1)·e^(st)`.
    #[must_use]
    pub fn derivative(&self, exps: &Exponents) -> Self {
        let mut terms = Vec::with_capacity(self.len() * 2);
        for t in &self.terms {
            terms.push(Term {
                c: t.c * exps.value(t.e),
                ..*t
            });
            if t.m > 0 {
                terms.push(Term {
                    c: t.c * f64::from(t.m),
                    m: t.m - 1,
                    e: t.e,
                });
            }
        }
        Self::from_terms(terms, Prune::NONE)
    }

    /// q(0) (only the terms with m = 0 contribute).
    #[must_use]
    pub fn at_zero(&self) -> C64 {
        self.terms.iter().filter(|t| t.m == 0).map(|t| t.c).sum()
    }

    /// q(t) by direct summation (reference evaluation; the fast path is in `eval`).
    #[must_use]
    pub fn eval(&self, exps: &Exponents, t: f64) -> C64 {
        self.terms
            .iter()
            .map(|term| {
                term.c
                    * t.powi(i32::try_from(term.m).unwrap_or(i32::MAX))
                    * (exps.value(term.e) * t).exp()
            })
            .sum()
    }

    /// The largest |c|.
    pub fn max_abs(&self) -> f64 {
        self.terms.iter().map(|t| t.c.norm()).fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> C64 {
        C64::new(re, im)
    }

    #[test]
    fn pruning_weighs_a_term_by_its_growth_over_the_horizon() {
        // 1e-18·t^8 is 1e-10 at t = 10 s: kept over a 10 s horizon, dropped over 1 s.
        let over_ten = Prune::new(1e-17, 10.0);
        assert!(over_ten.keeps(c(1e-18, 0.0), 8));
        assert!(!over_ten.keeps(c(1e-18, 0.0), 0));
        assert!(!Prune::new(1e-17, 1.0).keeps(c(1e-18, 0.0), 8));
        // A horizon below 1 s never prunes more than the floor alone.
        assert!(Prune::new(1e-17, 0.1).keeps(c(2e-17, 0.0), 3));
        // H^m overflowing keeps every non-zero term, and drops zeros and NaN.
        let huge = Prune::new(1e-17, 1e300);
        assert!(huge.keeps(c(1e-300, 0.0), 2));
        assert!(!huge.keeps(c(0.0, 0.0), 2));
        assert!(!huge.keeps(c(f64::NAN, 0.0), 2));
        assert!(!Prune::NONE.keeps(c(0.0, 0.0), 0));
        assert!(Prune::NONE.keeps(c(1e-300, 0.0), 0));
        let merged = QuasiPoly::from_terms(
            vec![
                Term {
                    c: c(1e-18, 0.0),
                    m: 8,
                    e: 0,
                },
                Term {
                    c: c(1e-18, 0.0),
                    m: 0,
                    e: 0,
                },
            ],
            over_ten,
        );
        assert_eq!(
            merged.terms.iter().map(|t| t.m).collect::<Vec<_>>(),
            vec![8]
        );
    }

    #[test]
    fn interning_merges_close_values_across_cells() {
        let mut exps = Exponents::new(1e-12);
        let a = exps.intern(c(0.5, -1.0));
        // A value that lands in a neighbouring grid cell but within tolerance.
        let cell = 16e-12_f64;
        let edge = c((0.5 / cell).floor() * cell, -1.0);
        let e1 = exps.intern(edge - c(1e-14, 0.0));
        let e2 = exps.intern(edge + c(1e-14, 0.0));
        assert_eq!(e1, e2);
        assert_eq!(exps.intern(c(0.5 + 1e-13, -1.0)), a);
        assert_ne!(exps.intern(c(0.5 + 1e-9, -1.0)), a);
    }

    #[test]
    fn product_and_derivative_match_pointwise() {
        let mut exps = Exponents::new(1e-12);
        let s1 = exps.intern(c(-0.1, 2.0));
        let s2 = exps.intern(c(-0.3, -0.5));
        let p = QuasiPoly::from_terms(
            vec![
                Term {
                    c: c(1.0, 0.5),
                    m: 0,
                    e: s1,
                },
                Term {
                    c: c(-0.2, 0.1),
                    m: 2,
                    e: s2,
                },
            ],
            Prune::NONE,
        );
        let q = QuasiPoly::from_terms(
            vec![
                Term {
                    c: c(0.3, 0.0),
                    m: 1,
                    e: s2,
                },
                Term {
                    c: c(0.0, 1.0),
                    m: 0,
                    e: s1,
                },
            ],
            Prune::NONE,
        );
        let pq = p.mul(&q, &mut exps, Prune::NONE);
        let dp = p.derivative(&exps);
        for t in [0.0, 0.3, 1.7, 4.0] {
            let want = p.eval(&exps, t) * q.eval(&exps, t);
            assert!((pq.eval(&exps, t) - want).norm() < 1e-13 * (1.0 + want.norm()));
            let h = 1e-5;
            let fd = (p.eval(&exps, t + h) - p.eval(&exps, t - h)) / (2.0 * h);
            assert!((dp.eval(&exps, t) - fd).norm() < 1e-8);
        }
        // Equal exponents merge: p·q has at most 3 distinct exponents (2s1, s1+s2, 2s2).
        let distinct: std::collections::BTreeSet<u32> = pq.terms.iter().map(|t| t.e).collect();
        assert_eq!(distinct.len(), 3);
    }

    #[test]
    fn pruning_drops_negligible_terms() {
        let q = QuasiPoly::from_terms(
            vec![
                Term {
                    c: c(1e-20, 0.0),
                    m: 0,
                    e: 0,
                },
                Term {
                    c: c(1.0, 0.0),
                    m: 1,
                    e: 0,
                },
                Term {
                    c: c(-1.0, 0.0),
                    m: 1,
                    e: 0,
                },
                Term {
                    c: c(2.0, 0.0),
                    m: 0,
                    e: 1,
                },
            ],
            Prune::new(1e-18, 1.0),
        );
        assert_eq!(q.len(), 1);
        assert_eq!(q.terms[0].e, 1);
    }
}
