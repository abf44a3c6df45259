//! GZ-table restoring: the righting lever of a hydrostatics table, scaled to a moment.
//!
//! ```text
//! R(x) = (ωn² / GM) · GZ(x),      GZ = the PCHIP interpolant of (angle, gz) on its odd extension
//! ```
//!
//! The interpolant is the one of `scipy.interpolate.PchipInterpolator` (monotone piecewise cubic
//! Hermite: Fritsch–Carlson interior slopes as a weighted harmonic mean, zero at local extrema,
//! and scipy's three-point end condition) applied to the table extended as an odd function,
//! (−aₙ … −a₁, 0, a₁ … aₙ), so that R(−x) = −R(x) and the slope at 0 comes from both sides.
//! GM is the given metacentric height or, by default, that slope at 0 (m/rad). Beyond the table's
//! last angle the moment is NaN: the integrators end a run there (`OutOfRange`), they never
//! extrapolate.
//!
//! Evaluation, O(1) for any table: [0, aₙ] is cut into B equal buckets no wider than the
//! smallest interval, so that a bucket holds at most one knot inside it; each bucket keeps the
//! cubic on either side of that knot, re-expressed in the bucket's own coordinate u ∈ [0, 1). A
//! uniform table has B = n and no knot inside any bucket. The potential (the energy to heel to x)
//! integrates the pieces exactly.
//!
//! Fritsch and Carlson, "Monotone piecewise cubic interpolation", SIAM J. Numer. Anal. 17 (1980);
//! Moler, *Numerical Computing with MATLAB*, §3.6 (`pchiptx`), whose end slopes scipy uses.

use crate::error::{PyFloat, Result, RollError};

/// The most buckets of a table: its smallest interval must be at least 1/4096 of its range.
pub const MAX_BUCKETS: usize = 4096;

/// A validated GZ table and its scaled PCHIP pieces.
#[derive(Debug, Clone, PartialEq)]
pub struct GzTable {
    angle: Vec<f64>,
    gz: Vec<f64>,
    /// PCHIP slopes of GZ at the knots (m/rad).
    slopes: Vec<f64>,
    natural_frequency: f64,
    gm: f64,
    scale: f64,
    /// The scaled moment on [aₖ, aₖ₊₁] as c0 + c1·s + c2·s² + c3·s³, s = |x| − aₖ.
    pieces: Vec<[f64; 4]>,
    /// V(aₖ) = ∫0^aₖ R.
    potential_at: Vec<f64>,
    max_angle: f64,
    /// Buckets per radian (B / aₙ).
    inv_width: f64,
    buckets: usize,
    /// B − 1, as a float.
    last_bucket: f64,
    /// The bucket coordinate of the knot inside bucket b, or +∞ when there is none.
    split: Vec<f64>,
    /// Bucket b's cubics in u, [e0, e1, e2, e3] of e0 + e1·u + e2·u² + e3·u³: left of its knot
    /// at 2b, right of it at 2b + 1.
    bucket_pieces: Vec<[f64; 4]>,
    /// The range [low, high) of w = |x|·B/aₙ in which each of `bucket_pieces` is the one
    /// [`GzView::locate`] returns (high = +∞ for the last bucket's last cubic).
    piece_low: Vec<f64>,
    piece_high: Vec<f64>,
}

impl GzTable {
    /// The table of `gz` (m) at `angle` (rad, strictly increasing from 0), scaled by ωn²/GM with
    /// `natural_frequency` ωn (rad/s) and `gm` (m; `None`: the curve's slope at 0).
    pub fn new(angle: &[f64], gz: &[f64], natural_frequency: f64, gm: Option<f64>) -> Result<Self> {
        validate_table(angle, gz)?;
        if !(natural_frequency.is_finite() && natural_frequency > 0.0) {
            return Err(crate::error::invalid(
                "natural_frequency",
                natural_frequency,
                "must be finite and > 0 (rad/s)",
            ));
        }
        let slopes = pchip_slopes_odd(angle, gz);
        let gm = match gm {
            Some(g) if g.is_finite() && g > 0.0 => g,
            Some(g) => return Err(crate::error::invalid("gm", g, "must be finite and > 0 (m)")),
            None if slopes[0] > 0.0 => slopes[0],
            None => {
                return Err(RollError::Invalid {
                    name: "gz".into(),
                    value: format!("a curve of slope {} m/rad at 0", PyFloat(slopes[0])),
                    requirement: "GM defaults to the slope at 0, which must be > 0: give gm".into(),
                });
            }
        };
        let scale = natural_frequency * natural_frequency / gm;
        if !scale.is_finite() {
            // ωn² or ωn²/GM overflows: say which of the two is out of proportion
            return Err(if (natural_frequency * natural_frequency).is_finite() {
                crate::error::invalid("gm", gm, "too small: ωn²/gm overflows (m)")
            } else {
                crate::error::invalid(
                    "natural_frequency",
                    natural_frequency,
                    "too large: ωn² overflows (rad/s)",
                )
            });
        }
        let n = angle.len() - 1;
        let pieces: Vec<[f64; 4]> = (0..n)
            .map(|k| {
                let c = hermite_piece(
                    angle[k],
                    angle[k + 1],
                    gz[k],
                    gz[k + 1],
                    slopes[k],
                    slopes[k + 1],
                );
                c.map(|value| value * scale)
            })
            .collect();
        let mut potential_at = vec![0.0; n + 1];
        for k in 0..n {
            potential_at[k + 1] =
                potential_at[k] + piece_integral(&pieces[k], angle[k + 1] - angle[k]);
        }
        if pieces
            .iter()
            .flatten()
            .chain(&potential_at)
            .any(|c| !c.is_finite())
        {
            return Err(RollError::Invalid {
                name: "gz".into(),
                value: format!("a curve scaled by ωn²/GM = {}", PyFloat(scale)),
                requirement: "its moment and potential must be finite (levers or scale too large)"
                    .into(),
            });
        }
        let mut table = Self {
            angle: angle.to_vec(),
            gz: gz.to_vec(),
            slopes,
            natural_frequency,
            gm,
            scale,
            pieces,
            potential_at,
            max_angle: angle[n],
            inv_width: 0.0,
            buckets: 0,
            last_bucket: 0.0,
            split: Vec::new(),
            bucket_pieces: Vec::new(),
            piece_low: Vec::new(),
            piece_high: Vec::new(),
        };
        table.build_buckets()?;
        Ok(table)
    }

    /// Cuts [0, aₙ] into equal buckets no wider than the smallest interval.
    fn build_buckets(&mut self) -> Result<()> {
        let a = &self.angle;
        let n = a.len() - 1;
        let smallest = a
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let ratio = self.max_angle / smallest;
        let nearest = ratio.round();
        let buckets = if (ratio - nearest).abs() <= 1e-9 * ratio {
            nearest
        } else {
            ratio.ceil()
        };
        if buckets > MAX_BUCKETS as f64 {
            return Err(RollError::Invalid {
                name: "angle".into(),
                value: format!("a smallest interval of 1/{} of the range", PyFloat(ratio)),
                requirement: format!(
                    "the angles are too unevenly spaced (the smallest interval must be at least \
                     1/{MAX_BUCKETS} of the range): merge close angles or resample the table"
                ),
            });
        }
        let buckets = buckets as usize;
        let width = self.max_angle / buckets as f64;
        let tolerance = 1e-9 * width;
        self.buckets = buckets;
        self.last_bucket = (buckets - 1) as f64;
        self.inv_width = buckets as f64 / self.max_angle;
        self.split = Vec::with_capacity(buckets);
        let mut pieces = Vec::with_capacity(2 * buckets);
        let mut k = 0;
        for b in 0..buckets {
            let low = b as f64 * width;
            while k + 1 < n && a[k + 1] <= low + tolerance {
                k += 1;
            }
            let left = shift(&self.pieces[k], low - a[k], width);
            let inside = k + 1 < n && a[k + 1] < low + width - tolerance;
            if inside {
                self.split.push((a[k + 1] - low) / width);
                pieces.push(left);
                pieces.push(shift(&self.pieces[k + 1], low - a[k + 1], width));
            } else {
                self.split.push(f64::INFINITY);
                pieces.push(left);
                pieces.push(left);
            }
        }
        self.bucket_pieces = pieces;
        self.build_piece_ranges();
        Ok(())
    }

    /// The range of w of each bucket cubic: bucket b is [b, b + 1) (the last one [b, ∞), as
    /// `locate` clamps), cut at the first w with w − b >= split. In the bucket w − b is exact
    /// (Sterbenz), so that first w is the smallest float >= b + split, found from the rounding
    /// error of the sum (Dekker's `FastTwoSum`: b >= 1 > split, or b = 0 and the sum is exact).
    fn build_piece_ranges(&mut self) {
        let buckets = self.buckets;
        self.piece_low = Vec::with_capacity(2 * buckets);
        self.piece_high = Vec::with_capacity(2 * buckets);
        for (b, &split) in self.split.iter().enumerate() {
            let low = b as f64;
            let high = if b + 1 == buckets {
                f64::INFINITY
            } else {
                low + 1.0
            };
            let cut = if split.is_finite() {
                let sum = low + split;
                let error = (low - sum) + split;
                if error > 0.0 { sum.next_up() } else { sum }
            } else {
                high
            };
            self.piece_low.extend([low, cut]);
            self.piece_high.extend([cut, high]);
        }
    }

    /// `R(x)`: NaN when |x| is beyond the last angle (or x is NaN).
    #[inline(always)]
    #[must_use]
    pub fn moment(&self, x: f64) -> f64 {
        self.view().moment(x)
    }

    /// `R'(x)` (1/s²): NaN beyond the last angle.
    #[inline(always)]
    #[must_use]
    pub fn stiffness(&self, x: f64) -> f64 {
        self.view().stiffness(x)
    }

    /// What the evaluation reads, by value: the kernels copy it once per tile, so that its
    /// slices stay in registers through the lane loop (loads through the table's own fields
    /// would be repeated after every store and keep the loop from vectorising).
    #[inline(always)]
    #[must_use]
    pub fn view(&self) -> GzView<'_> {
        GzView {
            inv_width: self.inv_width,
            last_bucket: self.last_bucket,
            max_angle: self.max_angle,
            splits: self.split.iter().any(|s| s.is_finite()),
            split: &self.split,
            pieces: &self.bucket_pieces,
            piece_low: &self.piece_low,
            piece_high: &self.piece_high,
        }
    }

    /// `V(x) = ∫0^x R`, the energy (per unit inertia, 1/s²·rad²) needed to heel to x: exact for
    /// the pieces; NaN beyond the last angle.
    #[must_use]
    pub fn potential(&self, x: f64) -> f64 {
        let ax = x.abs();
        if ax.is_nan() || ax > self.max_angle {
            return f64::NAN;
        }
        let n = self.pieces.len();
        let k = self
            .angle
            .partition_point(|&a| a <= ax)
            .saturating_sub(1)
            .min(n - 1);
        self.potential_at[k] + piece_integral(&self.pieces[k], ax - self.angle[k])
    }

    /// The first angle past upright where GZ returns to zero (0 when GZ <= 0 at the first angle
    /// after 0), or `None` when GZ stays positive up to the last angle.
    #[must_use]
    pub fn vanishing_stability_angle(&self) -> Option<f64> {
        if self.gz[1] <= 0.0 {
            return Some(0.0);
        }
        let j = (2..self.gz.len()).find(|&j| self.gz[j] <= 0.0)?;
        // on a PCHIP interval the cubic is monotone between its ends: one root, by bisection
        let c = &self.pieces[j - 1];
        let value = |s: f64| c[3].mul_add(s, c[2]).mul_add(s, c[1]).mul_add(s, c[0]);
        let (mut low, mut high) = (0.0, self.angle[j] - self.angle[j - 1]);
        for _ in 0..200 {
            let middle = 0.5 * (low + high);
            if middle <= low || middle >= high {
                break;
            }
            if value(middle) > 0.0 {
                low = middle;
            } else {
                high = middle;
            }
        }
        Some(self.angle[j - 1] + high)
    }

    /// R, R' or V (by `what`) at every `x` into `out`, in a copy compiled for FMA where the
    /// processor has it (the same bits as the scalar methods).
    pub fn evaluate_into(&self, what: Evaluate, x: &[f64], out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("fma") {
            // SAFETY: the processor has the FMA instructions this copy is compiled for.
            unsafe { self.evaluate_fma(what, x, out) };
            return;
        }
        self.evaluate_each(what, x, out);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    fn evaluate_fma(&self, what: Evaluate, x: &[f64], out: &mut [f64]) {
        self.evaluate_each(what, x, out);
    }

    #[inline(always)]
    fn evaluate_each(&self, what: Evaluate, x: &[f64], out: &mut [f64]) {
        let pairs = out.iter_mut().zip(x);
        match what {
            Evaluate::Moment => pairs.for_each(|(o, &v)| *o = self.moment(v)),
            Evaluate::Stiffness => pairs.for_each(|(o, &v)| *o = self.stiffness(v)),
            Evaluate::Potential => pairs.for_each(|(o, &v)| *o = self.potential(v)),
        }
    }

    /// The table's angles (rad), from 0.
    #[must_use]
    pub fn angle(&self) -> &[f64] {
        &self.angle
    }

    /// The table's GZ values (m).
    #[must_use]
    pub fn gz(&self) -> &[f64] {
        &self.gz
    }

    /// The PCHIP slopes of GZ at the angles (m/rad).
    #[must_use]
    pub fn slopes(&self) -> &[f64] {
        &self.slopes
    }

    /// ωn (rad/s).
    #[must_use]
    pub fn natural_frequency(&self) -> f64 {
        self.natural_frequency
    }

    /// The GM used for the scale (m): the given one, or the curve's slope at 0.
    #[must_use]
    pub fn gm(&self) -> f64 {
        self.gm
    }

    /// ωn²/GM (1/(s²·m)).
    #[must_use]
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The last angle of the table (rad).
    #[must_use]
    pub fn max_angle(&self) -> f64 {
        self.max_angle
    }

    /// The scaled moment's pieces on each interval, [c0, c1, c2, c3] in s = |x| − angle[k].
    #[must_use]
    pub fn pieces(&self) -> &[[f64; 4]] {
        &self.pieces
    }

    /// The number of equal buckets of the O(1) lookup.
    #[must_use]
    pub fn buckets(&self) -> usize {
        self.buckets
    }
}

const SIGN_BIT: u64 = 1 << 63;

/// The bucket lookup of a [`GzTable`], by value (see [`GzTable::view`]).
#[derive(Debug, Clone, Copy)]
pub struct GzView<'a> {
    inv_width: f64,
    last_bucket: f64,
    max_angle: f64,
    /// Whether any bucket holds a knot (a uniform table has none, and skips that lookup).
    splits: bool,
    split: &'a [f64],
    pieces: &'a [[f64; 4]],
    piece_low: &'a [f64],
    piece_high: &'a [f64],
}

impl GzView<'_> {
    /// `R(x)`: NaN when |x| is beyond the last angle (or x is NaN). The one formula of the
    /// table's moment.
    #[inline(always)]
    #[must_use]
    pub fn moment(&self, x: f64) -> f64 {
        let (u, index) = self.locate(x.abs());
        // SAFETY: the index comes from `locate`.
        self.evaluate(x, u, unsafe { self.piece_unchecked(index) })
    }

    /// R(x) from the cubic `piece` of x's bucket and x's coordinate `u` in it: the moment's
    /// formula once the lookup is done (the batch kernel reuses a lane's piece while the lane
    /// stays in its bucket).
    #[inline(always)]
    #[must_use]
    fn evaluate(&self, x: f64, u: f64, piece: [f64; 4]) -> f64 {
        let [e0, e1, e2, e3] = piece;
        let value = e3.mul_add(u, e2).mul_add(u, e1).mul_add(u, e0);
        // odd: the sign of x on G(|x|) (G itself may be negative past the vanishing angle)
        let odd = f64::from_bits(value.to_bits() ^ (x.to_bits() & SIGN_BIT));
        if x.abs() <= self.max_angle {
            odd
        } else {
            f64::NAN
        }
    }

    /// `R'(x)` (1/s²): NaN beyond the last angle.
    #[inline(always)]
    #[must_use]
    pub fn stiffness(&self, x: f64) -> f64 {
        let (u, index) = self.locate(x.abs());
        // SAFETY: the index comes from `locate`.
        let [_, e1, e2, e3] = unsafe { self.piece_unchecked(index) };
        let value = (3.0 * e3).mul_add(u, 2.0 * e2).mul_add(u, e1) * self.inv_width;
        if x.abs() <= self.max_angle {
            value
        } else {
            f64::NAN
        }
    }

    /// The largest |x| at which the moment is defined.
    #[must_use]
    pub fn max_angle(&self) -> f64 {
        self.max_angle
    }

    /// The cubic at `index`, unchecked (so that the loads vectorise as gathers).
    ///
    /// # Safety
    ///
    /// `index` must be one that [`Self::locate`] returned.
    #[inline(always)]
    #[must_use]
    unsafe fn piece_unchecked(&self, index: usize) -> [f64; 4] {
        debug_assert!(index < self.pieces.len());
        // SAFETY: the caller's index came from `locate`, which returns one below pieces.len().
        unsafe { *self.pieces.get_unchecked(index) }
    }

    /// The bucket coordinate u of |x| and the index of its cubic, below `pieces.len()` for
    /// every x (NaN included), so that the loads need no bounds check and vectorise as gathers.
    #[inline(always)]
    #[must_use]
    fn locate(&self, ax: f64) -> (f64, usize) {
        let w = ax * self.inv_width;
        // min returns the other argument for a NaN: b is an integer in [0, B − 1] for every x
        let b = w.floor().min(self.last_bucket);
        let u = w - b;
        // SAFETY: b is finite and in [0, 4095] (above), so the conversion is exact; through i32,
        // which every vector unit converts to directly.
        let b = unsafe { b.to_int_unchecked::<i32>() } as usize;
        // SAFETY: b < B = split.len(), and pieces holds 2·B cubics.
        let right = self.splits && u >= unsafe { *self.split.get_unchecked(b) };
        (u, 2 * b + usize::from(right))
    }
}

/// What [`GzTable::evaluate_into`] computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Evaluate {
    Moment,
    Stiffness,
    Potential,
}

fn validate_table(angle: &[f64], gz: &[f64]) -> Result<()> {
    if angle.len() < 3 {
        return Err(RollError::Invalid {
            name: "angle".into(),
            value: format!("{} points", angle.len()),
            requirement: "a GZ table needs at least 3 (0 and two more angles)".into(),
        });
    }
    if gz.len() != angle.len() {
        return Err(RollError::Invalid {
            name: "gz".into(),
            value: format!("{} values", gz.len()),
            requirement: format!("must have one value per angle ({})", angle.len()),
        });
    }
    for (name, values) in [("angle", angle), ("gz", gz)] {
        if let Some(index) = values.iter().position(|v| !v.is_finite()) {
            return Err(RollError::NonFiniteElement {
                name,
                index,
                value: values[index],
            });
        }
    }
    if angle[0] != 0.0 {
        return Err(crate::error::invalid(
            "angle[0]",
            angle[0],
            "the table must start at 0 (upright)",
        ));
    }
    if let Some(k) = (1..angle.len()).find(|&k| angle[k] <= angle[k - 1]) {
        return Err(RollError::Invalid {
            name: format!("angle[{k}]"),
            value: PyFloat(angle[k]).to_string(),
            requirement: format!(
                "must be greater than angle[{}] = {} (the angles must increase strictly from 0)",
                k - 1,
                PyFloat(angle[k - 1])
            ),
        });
    }
    if gz[0] != 0.0 {
        return Err(crate::error::invalid(
            "gz[0]",
            gz[0],
            "must be 0 (GZ vanishes upright)",
        ));
    }
    Ok(())
}

/// The PCHIP slopes at the positive knots of the table's odd extension, as scipy computes them
/// for `PchipInterpolator(concat(-angle[:0:-1], angle), concat(-gz[:0:-1], gz))`.
fn pchip_slopes_odd(angle: &[f64], gz: &[f64]) -> Vec<f64> {
    let n = angle.len() - 1;
    let x: Vec<f64> = angle[1..]
        .iter()
        .rev()
        .map(|a| -a)
        .chain(angle.iter().copied())
        .collect();
    let y: Vec<f64> = gz[1..]
        .iter()
        .rev()
        .map(|g| -g)
        .chain(gz.iter().copied())
        .collect();
    let slopes = pchip_slopes(&x, &y);
    slopes[n..].to_vec()
}

/// scipy's `PchipInterpolator._find_derivatives` for at least three points.
fn pchip_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let m = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let delta: Vec<f64> = (0..m - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
    let mut d = vec![0.0; m];
    for k in 1..m - 1 {
        let (left, right) = (delta[k - 1], delta[k]);
        if sign(left) != sign(right) || left == 0.0 || right == 0.0 {
            continue;
        }
        let w1 = 2.0 * h[k] + h[k - 1];
        let w2 = h[k] + 2.0 * h[k - 1];
        let harmonic_mean = (w1 / left + w2 / right) / (w1 + w2);
        d[k] = 1.0 / harmonic_mean;
    }
    d[0] = edge_slope(h[0], h[1], delta[0], delta[1]);
    d[m - 1] = edge_slope(h[m - 2], h[m - 3], delta[m - 2], delta[m - 3]);
    d
}

/// scipy's `_edge_case`: the one-sided three-point slope, kept shape-preserving.
fn edge_slope(h0: f64, h1: f64, m0: f64, m1: f64) -> f64 {
    let d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
    if sign(d) != sign(m0) {
        0.0
    } else if sign(m0) != sign(m1) && d.abs() > 3.0 * m0.abs() {
        3.0 * m0
    } else {
        d
    }
}

/// numpy's sign: -1, 0 or 1.
fn sign(value: f64) -> i8 {
    if value > 0.0 {
        1
    } else if value < 0.0 {
        -1
    } else {
        0
    }
}

/// scipy's `CubicHermiteSpline` piece on [x0, x1], in s = x − x0: [c0, c1, c2, c3].
fn hermite_piece(x0: f64, x1: f64, y0: f64, y1: f64, d0: f64, d1: f64) -> [f64; 4] {
    let h = x1 - x0;
    let slope = (y1 - y0) / h;
    let t = (d0 + d1 - 2.0 * slope) / h;
    [y0, d0, (slope - d0) / h - t, t / h]
}

/// ∫0^s of c0 + c1·s + c2·s² + c3·s³.
fn piece_integral(c: &[f64; 4], s: f64) -> f64 {
    s * (c[3] / 4.0)
        .mul_add(s, c[2] / 3.0)
        .mul_add(s, c[1] / 2.0)
        .mul_add(s, c[0])
}

/// The cubic p(s) re-expressed in u, with s = delta + width·u.
fn shift(c: &[f64; 4], delta: f64, width: f64) -> [f64; 4] {
    let [c0, c1, c2, c3] = *c;
    let e0 = c3.mul_add(delta, c2).mul_add(delta, c1).mul_add(delta, c0);
    let e1 = width * (3.0 * c3).mul_add(delta, 2.0 * c2).mul_add(delta, c1);
    let e2 = width * width * (3.0 * c3).mul_add(delta, c2);
    let e3 = width * width * width * c3;
    [e0, e1, e2, e3]
}

pub mod lanes;
#[cfg(test)]
mod tests;
