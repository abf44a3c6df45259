//! The homotopy-perturbation expansion of one stage, to any order.
//!
//! ```text
//! x'' + d1·x' + c1·x + N(x, x', t) = F(t),   F = Σ_k M_k·cos(W_k·t + p_k)
//! N = s2·v² + d3·v³ + d2·|v|·v + c3·x³ + c5·x⁵ + q(t)·R1(x),   q = a·cos(We·t + pe)
//! x = x0 + p·x1 + p²·x2 + ...   (p -> 1)
//! L[x0] = F(t),                     x0(0) = x(0), x0'(0) = x'(0)
//! L[xn] = -[p^(n-1)] N(X(p), V(p)),  xn(0) = 0,    xn'(0) = 0,    n >= 1
//! ```
//!
//! The p-coefficients of X², X³, X⁴, X⁵ (and of V², V³) are Cauchy products of the truncated
//! series, extended by one coefficient per order. |V|·V is `|v0|·v0 + 2|v0|·W + sign(v0)·W²`
//! with `W = V - v0`, the three functions of v0 by Fourier series ([`super::fourier`]). The
//! parametric term is expanded with the other nonlinear terms (its p-coefficient is
//! `q·R1` of the p-coefficients of X), so the zeroth-order operator stays the linear one; the
//! wave components all enter `L[x0] = F`.

use super::cost::{Ledger, MARGIN};
use super::fourier::{SinusoidSeries, single_sinusoid, sinusoid_series};
use super::linear::LinearOperator;
use super::model::HpmModel;
use super::qpoly::{C64, Exponents, Prune, QuasiPoly, Term};
use crate::error::{Result, RollError};
use crate::model::{Harmonic, Restoring};

/// Terms whose size over the stage's horizon (|c|·H^m, [`Prune`]) is below this fraction of
/// the largest coefficient of x0 are dropped as they appear (they are below the rounding of the
/// sum there).
pub const PRUNE_RELATIVE: f64 = 1e-17;

/// The pruning horizon of a single-stage series, in periods 2π/|r| of its linear operator's
/// slower root. Beyond it a term dropped there may exceed the rounding (its error estimate,
/// from the residual of the series as built, then shows it). Ten periods keep every term that
/// matters in the 30 s of a forced undamped series at ω = 1 rad/s; 300 (the span of
/// [`super::linear::NEAR_RESONANCE_PERIODS`]) cost a three-component forced series of order 5
/// three times its terms (24118 against 8680 at one period).
pub const SINGLE_STAGE_PERIODS: f64 = 10.0;

/// Exponents closer than this fraction of the operator's scale (|d1| + √|c1| + W) are one.
pub const EXPONENT_TOLERANCE: f64 = 1e-10;

/// The default largest number of terms one stage may hold (all orders and power-series coefficients
/// together); beyond it the build is refused, with advice, rather than left to exhaust memory.
pub const MAX_TERMS: usize = 400_000;

/// The default most term products (pairs multiplied) one stage may take; beyond it the build is
/// refused with advice (fewer harmonics, a lower order, stages). A product costs 0.03 to 3.3 µs
/// here, the more the more distinct exponents the series holds (hash lookups of exponent sums),
/// so this bounds a build at about two minutes: Example 2 with |v|·v at order 12 (31
/// harmonics) takes some 2e7 products and 6 s; order 6 with 1001 harmonics is refused after 108 s.
pub const MAX_PRODUCTS: u64 = 30_000_000;

/// The products spent so far on one stage, checked against [`MAX_PRODUCTS`] before each
/// multiplication, and Ctrl-C asked every million products.
struct Work<'a> {
    products: u64,
    limit: u64,
    since_check: u64,
    order: usize,
    reached: usize,
    interrupted: &'a dyn Fn() -> bool,
}

impl Work<'_> {
    fn charge(&mut self, a: &QuasiPoly, b: &QuasiPoly) -> Result<()> {
        let pairs = (a.len() as u64) * (b.len() as u64);
        self.products += pairs;
        self.since_check += pairs;
        if self.products > self.limit {
            return Err(RollError::SeriesTooExpensive {
                order: self.order,
                reached: self.reached,
                products: self.products,
                limit: self.limit,
            });
        }
        if self.since_check > 1_000_000 {
            self.since_check = 0;
            if (self.interrupted)() {
                return Err(RollError::Interrupted);
            }
        }
        Ok(())
    }

    fn mul(&mut self, a: &QuasiPoly, b: &QuasiPoly, exps: &mut Exponents) -> Result<QuasiPoly> {
        self.charge(a, b)?;
        Ok(a.mul(b, exps, Prune::NONE))
    }
}

/// What to build.
#[derive(Debug, Clone, Copy)]
pub struct StageSpec {
    /// The number of terms x0 ... x_(order-1).
    pub order: usize,
    /// Harmonics K of the Fourier series of |v|·v.
    pub harmonics: usize,
    /// The start time of the stage: the wave phase is shifted by W·t0.
    pub t0: f64,
    /// The most terms the stage may hold.
    pub max_terms: usize,
    /// The most term products the build may take.
    pub max_products: u64,
    /// The longest |t - t0| (s) the stage is evaluated at: h for a multistage series, None for
    /// a single stage (then [`SINGLE_STAGE_PERIODS`] natural periods). Terms are pruned over it.
    pub horizon: Option<f64>,
}

/// The terms x0 ... x_(order-1) of one stage, in local time τ = t - t0.
#[derive(Debug, Clone)]
pub struct StageSeries {
    pub exps: Exponents,
    pub op: LinearOperator,
    /// `x_n`, n = 0 .. order-1.
    pub orders: Vec<QuasiPoly>,
    pub t0: f64,
    /// The term products each order `x_1` ... `x_(order-1)` took, and their floors.
    pub cost: Ledger,
}

/// The p-coefficients of a power of a series, grown one coefficient at a time.
#[derive(Default)]
struct Powers {
    p2: Vec<QuasiPoly>,
    p3: Vec<QuasiPoly>,
    p4: Vec<QuasiPoly>,
    p5: Vec<QuasiPoly>,
}

/// The term products [`cauchy`] takes for the same arguments (without taking them).
fn cauchy_pairs(a: &[QuasiPoly], b: &[QuasiPoly], j: usize, lo: usize, same: bool) -> u64 {
    if j < 2 * lo {
        return 0;
    }
    (lo..=j - lo)
        .take_while(|&i| !(same && i > j - i))
        .map(|i| (a[i].len() as u64) * (b[j - i].len() as u64))
        .sum()
}

/// `Σ_(i=lo..=j-lo) a_i·b_(j-i)`; when `a` and `b` are the same series the symmetric pairs are
/// computed once.
#[allow(clippy::too_many_arguments)]
fn cauchy(
    a: &[QuasiPoly],
    b: &[QuasiPoly],
    j: usize,
    lo: usize,
    same: bool,
    exps: &mut Exponents,
    prune: Prune,
    work: &mut Work<'_>,
) -> Result<QuasiPoly> {
    let mut terms: Vec<Term> = Vec::new();
    if j < 2 * lo {
        return Ok(QuasiPoly::zero());
    }
    for (i, ai) in a.iter().enumerate().take(j - lo + 1).skip(lo) {
        let k = j - i;
        if same && i > k {
            break;
        }
        let product = work.mul(ai, &b[k], exps)?;
        let w = if same && i < k { 2.0 } else { 1.0 };
        terms.extend(product.terms.iter().map(|t| Term { c: t.c * w, ..*t }));
    }
    Ok(QuasiPoly::from_terms(terms, prune))
}

impl Powers {
    /// Coefficient j of X², X³ (and X⁴, X⁵ when `fifth`) from the coefficients 0..=j of X.
    fn extend(
        &mut self,
        x: &[QuasiPoly],
        j: usize,
        fifth: bool,
        exps: &mut Exponents,
        prune: Prune,
        work: &mut Work<'_>,
    ) -> Result<()> {
        self.p2.push(cauchy(x, x, j, 0, true, exps, prune, work)?);
        self.p3
            .push(cauchy(x, &self.p2, j, 0, false, exps, prune, work)?);
        if fifth {
            self.p4
                .push(cauchy(&self.p2, &self.p2, j, 0, true, exps, prune, work)?);
            self.p5
                .push(cauchy(x, &self.p4, j, 0, false, exps, prune, work)?);
        }
        Ok(())
    }

    fn terms(&self) -> usize {
        [&self.p2, &self.p3, &self.p4, &self.p5]
            .iter()
            .flat_map(|v| v.iter())
            .map(QuasiPoly::len)
            .sum()
    }
}

fn real(x: f64) -> C64 {
    C64::new(x, 0.0)
}

/// `M·cos(W·(t0 + τ) + φ)` as a quasi-polynomial in τ: `(M/2)·e^(iψ)·e^(iWτ)` and its
/// conjugate, ψ = W·t0 + φ (one constant term when W = 0).
fn cosine_terms(h: &Harmonic, t0: f64, exps: &mut Exponents) -> Vec<Term> {
    let psi = h.frequency.mul_add(t0, h.phase);
    if h.frequency == 0.0 {
        let e = exps.intern(real(0.0));
        return vec![Term {
            c: real(h.amplitude * psi.cos()),
            m: 0,
            e,
        }];
    }
    let half = C64::from_polar(0.5 * h.amplitude, psi);
    let e_plus = exps.intern(C64::new(0.0, h.frequency));
    let e_minus = exps.intern(C64::new(0.0, -h.frequency));
    vec![
        Term {
            c: half,
            m: 0,
            e: e_plus,
        },
        Term {
            c: half.conj(),
            m: 0,
            e: e_minus,
        },
    ]
}

/// The wave moment `Σ_k M_k·cos(W_k·(t0 + τ) + φ_k)` as a quasi-polynomial in τ: the components
/// superposed (components of one frequency merged).
fn forcing_terms(model: &HpmModel, t0: f64, exps: &mut Exponents) -> QuasiPoly {
    let mut terms = Vec::with_capacity(2 * model.forcing.len());
    for h in &model.forcing {
        terms.extend(cosine_terms(h, t0, exps));
    }
    QuasiPoly::from_terms(terms, Prune::NONE)
}

/// The parametric cosine `q(τ) = a·cos(We·(t0 + τ) + pe)` as a quasi-polynomial, with R1.
fn parametric_terms(
    model: &HpmModel,
    t0: f64,
    exps: &mut Exponents,
) -> Option<(QuasiPoly, Restoring)> {
    let p = model.parametric?;
    let h = Harmonic {
        amplitude: p.amplitude,
        frequency: p.frequency,
        phase: p.phase,
    };
    Some((
        QuasiPoly::from_terms(cosine_terms(&h, t0, exps), Prune::NONE),
        p.r1,
    ))
}

/// The coefficients of N that the expansion needs, read once from the model.
#[derive(Debug, Clone, Copy)]
struct Nonlinear {
    c3: f64,
    c5: f64,
    /// R1's cubic and quintic coefficients (0 without a parametric term).
    r1_c3: f64,
    r1_c5: f64,
    square: f64,
    cubic: f64,
    quadratic: f64,
}

impl Nonlinear {
    /// The coefficients; the powers of X are those of R0 and of R1 (the parametric term).
    fn of(model: &HpmModel) -> Self {
        let (d, r) = (model.damping, model.restoring);
        let r1 = model.parametric.map_or(Restoring::default(), |p| p.r1);
        Self {
            c3: r.c3,
            c5: r.c5,
            r1_c3: r1.c3,
            r1_c5: r1.c5,
            square: d.square,
            cubic: d.cubic,
            quadratic: d.quadratic,
        }
    }

    /// Whether X⁴ and X⁵ are needed (a quintic term, of R0 or R1).
    fn fifth(&self) -> bool {
        self.c5 != 0.0 || self.r1_c5 != 0.0
    }

    /// Whether the powers of X are needed (c3 or c5, of R0 or R1).
    fn restoring(&self) -> bool {
        self.c3 != 0.0 || self.r1_c3 != 0.0 || self.fifth()
    }

    /// Whether the powers of V are needed (s2·v² or d3·v³).
    fn polynomial_damping(&self) -> bool {
        self.square != 0.0 || self.cubic != 0.0
    }
}

/// The exponent table of one stage, merging exponents closer than [`EXPONENT_TOLERANCE`] of
/// the operator's scale |d1| + √|c1| + W (W the largest wave or parametric frequency).
fn exponent_table(model: &HpmModel) -> Exponents {
    let w = model.fastest_frequency();
    let scale = model.damping.linear.abs() + model.restoring.c1.abs().sqrt() + w;
    Exponents::new(EXPONENT_TOLERANCE * scale.max(1e-300))
}

/// The Fourier series of |v0|·v0, |v0| and sign(v0) when the model has |v|·v damping (None
/// without it, or when v0 vanishes), or an error when v0 is not one damped sinusoid.
fn abs_damping_series(
    model: &HpmModel,
    v0: &QuasiPoly,
    harmonics: usize,
    exps: &mut Exponents,
) -> Result<Option<SinusoidSeries>> {
    let quadratic = model.damping.quadratic;
    if quadratic == 0.0 {
        return Ok(None);
    }
    match single_sinusoid(v0, exps) {
        Some(Some((u, root))) => Ok(Some(sinusoid_series(u, root, harmonics, exps))),
        Some(None) => Ok(None),
        None => Err(RollError::InvalidArgument {
            name: "damping.quadratic",
            value: format!("{quadratic}"),
            requirement: "the HPM series of |v|·v damping needs x0 to be one damped \
                          sinusoid: an unforced, underdamped (d1² < 4·c1) model; use \
                          RK4 (simulate) for this model",
        }),
    }
}

/// The expansion of one stage in progress: `x_0` ... `x_n`, their derivatives, and the
/// p-coefficients of the nonlinear terms built so far.
struct Expansion<'a> {
    nonlinear: Nonlinear,
    sinusoid: Option<SinusoidSeries>,
    /// The parametric cosine q(τ) and R1.
    parametric: Option<(QuasiPoly, Restoring)>,
    xs: Vec<QuasiPoly>,
    vs: Vec<QuasiPoly>,
    x_powers: Powers,
    v_powers: Powers,
    /// `[p^j] W²`, `W = V - v0` (for |V|·V).
    w2: Vec<QuasiPoly>,
    prune: Prune,
    work: Work<'a>,
    /// What each order cost, and its floor.
    ledger: Ledger,
}

impl Expansion<'_> {
    /// `[p^j] (c3·X³ + c5·X⁵ + q·R1(X))`, the powers of X extended by one coefficient.
    fn restoring_part(&mut self, j: usize, exps: &mut Exponents) -> Result<Vec<(C64, QuasiPoly)>> {
        let n = self.nonlinear;
        if !n.restoring() {
            return self.parametric_part(j, exps);
        }
        let p = &mut self.x_powers;
        p.extend(&self.xs, j, n.fifth(), exps, self.prune, &mut self.work)?;
        let mut parts = vec![(real(n.c3), p.p3[j].clone())];
        if n.fifth() {
            parts.push((real(n.c5), p.p5[j].clone()));
        }
        parts.extend(self.parametric_part(j, exps)?);
        Ok(parts)
    }

    /// `[p^j] q·R1(X) = q·(c1'·x_j + c3'·[p^j]X³ + c5'·[p^j]X⁵)`, the powers of X already
    /// extended to j (one product with the two terms of q).
    fn parametric_part(&mut self, j: usize, exps: &mut Exponents) -> Result<Vec<(C64, QuasiPoly)>> {
        let Some((q, r1)) = &self.parametric else {
            return Ok(Vec::new());
        };
        let p = &self.x_powers;
        let mut parts = vec![(real(r1.c1), &self.xs[j])];
        if r1.c3 != 0.0 {
            parts.push((real(r1.c3), &p.p3[j]));
        }
        if r1.c5 != 0.0 {
            parts.push((real(r1.c5), &p.p5[j]));
        }
        let r1x = QuasiPoly::linear_combination(&parts, self.prune);
        let product = self.work.mul(q, &r1x, exps)?;
        Ok(vec![(real(1.0), product)])
    }

    /// `[p^j] (s2·V² + d3·V³)`, the powers of V extended by one coefficient.
    fn polynomial_damping_part(
        &mut self,
        j: usize,
        exps: &mut Exponents,
    ) -> Result<Vec<(C64, QuasiPoly)>> {
        let n = self.nonlinear;
        if !n.polynomial_damping() {
            return Ok(Vec::new());
        }
        let p = &mut self.v_powers;
        p.extend(&self.vs, j, false, exps, self.prune, &mut self.work)?;
        Ok(vec![
            (real(n.square), p.p2[j].clone()),
            (real(n.cubic), p.p3[j].clone()),
        ])
    }

    /// `[p^j] d2·|V|·V`: `|v0|·v0` for j = 0, else `2|v0|·v_j + sign(v0)·[p^j] W²`.
    fn abs_damping_part(
        &mut self,
        j: usize,
        exps: &mut Exponents,
    ) -> Result<Vec<(C64, QuasiPoly)>> {
        let Some(series) = &self.sinusoid else {
            return Ok(Vec::new());
        };
        let w2 = cauchy(
            &self.vs,
            &self.vs,
            j,
            1,
            true,
            exps,
            self.prune,
            &mut self.work,
        )?;
        self.w2.push(w2);
        let absvv = if j == 0 {
            series.abs_times.clone()
        } else {
            let first = self.work.mul(&series.abs, &self.vs[j], exps)?;
            let second = self.work.mul(&series.sign, &self.w2[j], exps)?;
            QuasiPoly::linear_combination(&[(real(2.0), &first), (real(1.0), &second)], self.prune)
        };
        Ok(vec![(real(self.nonlinear.quadratic), absvv)])
    }

    /// The right-hand side of `L[x_(j+1)] = -[p^j] N(X(p), V(p))`.
    fn next_rhs(&mut self, j: usize, exps: &mut Exponents) -> Result<QuasiPoly> {
        let before = self.work.products;
        let mut parts = self.restoring_part(j, exps)?;
        parts.extend(self.polynomial_damping_part(j, exps)?);
        parts.extend(self.abs_damping_part(j, exps)?);
        self.ledger.products.push(self.work.products - before);
        let refs: Vec<(C64, &QuasiPoly)> = parts.iter().map(|(c, q)| (-*c, q)).collect();
        Ok(QuasiPoly::linear_combination(&refs, self.prune))
    }

    /// A lower bound of the products the next order (the right-hand side of `x_(j+1)`) will
    /// take: those of its first Cauchy products and of `|v0|·v_j`, whose operands are known.
    fn next_floor(&self, j: usize) -> u64 {
        let n = self.nonlinear;
        let mut floor = 0;
        if n.restoring() {
            floor += cauchy_pairs(&self.xs, &self.xs, j, 0, true);
        }
        if n.polynomial_damping() {
            floor += cauchy_pairs(&self.vs, &self.vs, j, 0, true);
        }
        if let Some(series) = &self.sinusoid {
            floor += cauchy_pairs(&self.vs, &self.vs, j, 1, true);
            if j > 0 {
                floor += (series.abs.len() as u64) * (self.vs[j].len() as u64);
            }
        }
        if let Some((q, r1)) = &self.parametric
            && r1.c1 != 0.0
        {
            // q·R1(X) takes at least q·(c1'·x_j).
            floor += (q.len() as u64) * (self.xs[j].len() as u64);
        }
        floor
    }

    /// Refuses, before the next order (`x_n`, n = built + 1) is built, a build whose estimated
    /// cost ([`super::cost`]) exceeds [`MARGIN`] times the products limit.
    fn refuse_early(&mut self, order: usize) -> Result<()> {
        let built = self.ledger.products.len();
        let floor = self.next_floor(built);
        let terms: Vec<usize> = self.xs.iter().map(QuasiPoly::len).collect();
        let estimate = self.ledger.estimate(order, floor, &terms);
        self.ledger.floors.push(floor);
        self.ledger.estimates.push(estimate);
        match estimate {
            Some(products) if products > MARGIN * self.work.limit as f64 => {
                Err(RollError::SeriesTooExpensiveEstimated {
                    order,
                    built,
                    products,
                    limit: self.work.limit,
                })
            }
            _ => Ok(()),
        }
    }

    /// Terms held: every order, its derivative and every power-series coefficient.
    fn held(&self) -> usize {
        let series: usize = self
            .xs
            .iter()
            .chain(&self.vs)
            .chain(&self.w2)
            .map(QuasiPoly::len)
            .sum();
        series + self.x_powers.terms() + self.v_powers.terms()
    }
}

/// Builds x0 ... x_(order-1) from the state (`x_init`, `v_init`) at the stage start.
///
/// `interrupted` is asked between orders (and every million term products).
pub fn build_stage(
    model: &HpmModel,
    x_init: f64,
    v_init: f64,
    spec: &StageSpec,
    interrupted: &dyn Fn() -> bool,
) -> Result<StageSeries> {
    let mut exps = exponent_table(model);
    let op = LinearOperator::new(model.damping.linear, model.restoring.c1, &mut exps);
    let force = forcing_terms(model, spec.t0, &mut exps);
    let x0 = op.solve(&force, x_init, v_init, &exps, Prune::NONE);
    let v0 = x0.derivative(&exps);
    let horizon = spec.horizon.unwrap_or_else(|| {
        // The slower root: an overdamped operator's longer time scale.
        let slowest = op.roots[0].norm().min(op.roots[1].norm());
        SINGLE_STAGE_PERIODS * std::f64::consts::TAU / slowest
    });
    let prune = Prune::new(PRUNE_RELATIVE * x0.max_abs().max(v0.max_abs()), horizon);
    let sinusoid = abs_damping_series(model, &v0, spec.harmonics, &mut exps)?;
    let parametric = parametric_terms(model, spec.t0, &mut exps);
    let mut expansion = Expansion {
        nonlinear: Nonlinear::of(model),
        sinusoid,
        parametric,
        xs: vec![x0],
        vs: vec![v0],
        x_powers: Powers::default(),
        v_powers: Powers::default(),
        w2: Vec::new(),
        prune,
        work: Work {
            products: 0,
            limit: spec.max_products,
            since_check: 0,
            order: spec.order,
            reached: 0,
            interrupted,
        },
        ledger: Ledger::default(),
    };
    for n in 1..spec.order {
        if interrupted() {
            return Err(RollError::Interrupted);
        }
        expansion.work.reached = n;
        expansion.refuse_early(spec.order)?;
        let rhs = expansion.next_rhs(n - 1, &mut exps)?;
        let xn = op.solve(&rhs, 0.0, 0.0, &exps, prune);
        expansion.vs.push(xn.derivative(&exps));
        expansion.xs.push(xn);
        let held = expansion.held();
        if held > spec.max_terms {
            return Err(RollError::SeriesTooLarge {
                order: spec.order,
                reached: n,
                terms: held,
                limit: spec.max_terms,
            });
        }
    }
    Ok(StageSeries {
        exps,
        op,
        orders: expansion.xs,
        t0: spec.t0,
        cost: expansion.ledger,
    })
}

impl StageSeries {
    /// x = x0 + x1 + ... (p = 1), merged.
    #[must_use]
    pub fn sum(&self) -> QuasiPoly {
        let parts: Vec<(C64, &QuasiPoly)> = self.orders.iter().map(|q| (real(1.0), q)).collect();
        QuasiPoly::linear_combination(&parts, Prune::NONE)
    }

    /// The number of terms of x0 ... x_(order-1).
    pub fn term_count(&self) -> usize {
        self.orders.iter().map(QuasiPoly::len).sum()
    }
}
