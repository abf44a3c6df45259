//! The table as the batch kernel's lanes read it: each lane keeps the cubic it last used.
//!
//! ```text
//! w = |x|·B/aₙ;  lane l keeps its cubic, the cubic's bucket b and its range [low, high) of w
//! R(x) = kept cubic at u = w − b   where low <= w < high   (what GzView::moment computes)
//!      = GzView::moment(x)         elsewhere, and the lane keeps the new cubic
//! ```
//!
//! Between the stages of a sweep's steps a lane seldom leaves its cubic (in the benchmark of
//! issue 9, a decay from 0.5 rad on 61 points at dt = 0.05 s, at 5 % of its half steps), while
//! a lookup (four gathers) costs more than the rest of a stage. So a stage evaluates every lane
//! from its kept cubic in one branch-free pass, noting the lanes outside their range, and
//! evaluates those few again one by one. Inside the range `locate` returns the kept cubic and
//! the same u (w − b, exact in the bucket), so every lane gets [`GzView::moment`]'s bits.

use super::GzView;
use crate::step::LANES;

/// The cubic each lane of a tile keeps, with where it holds.
#[derive(Debug, Clone)]
#[repr(C, align(64))]
pub struct LanePieces {
    /// [e0, e1, e2, e3] of each lane's cubic e0 + e1·u + e2·u² + e3·u³, one array each.
    coefficients: [[f64; LANES]; 4],
    /// Its bucket b (u = w − b), and the range [low, high) of w where it is the one.
    base: [f64; LANES],
    low: [f64; LANES],
    high: [f64; LANES],
}

impl Default for LanePieces {
    /// No cubic yet: every range is empty (NaN), so the first stage looks every lane up.
    fn default() -> Self {
        Self {
            coefficients: [[0.0; LANES]; 4],
            base: [f64::NAN; LANES],
            low: [f64::NAN; LANES],
            high: [f64::NAN; LANES],
        }
    }
}

impl LanePieces {
    /// R(x[l]) of every lane into `out`, the bits of [`GzView::moment`]; the lanes that left
    /// their cubic keep the new one.
    #[inline(always)]
    pub fn moments(&mut self, view: &GzView<'_>, x: &[f64; LANES], out: &mut [f64; LANES]) {
        let mut outside = [false; LANES];
        let e = &self.coefficients;
        for l in 0..LANES {
            let w = x[l].abs() * view.inv_width;
            outside[l] = !(w >= self.low[l] && w < self.high[l]);
            let piece = [e[0][l], e[1][l], e[2][l], e[3][l]];
            out[l] = view.evaluate(x[l], w - self.base[l], piece);
        }
        let mut left = lane_mask(&outside);
        while left != 0 {
            let l = left.trailing_zeros() as usize;
            left &= left - 1;
            out[l] = self.look_up(view, l, x[l]);
        }
    }

    /// Lane l's cubic at x, by [`GzView::locate`], kept; R(x).
    #[inline(always)]
    fn look_up(&mut self, view: &GzView<'_>, l: usize, x: f64) -> f64 {
        let (u, index) = view.locate(x.abs());
        // SAFETY: the index comes from `locate`.
        let piece = unsafe { view.piece_unchecked(index) };
        for (k, e) in piece.into_iter().enumerate() {
            self.coefficients[k][l] = e;
        }
        // index = 2·b + (right of the knot)
        self.base[l] = (index / 2) as f64;
        self.low[l] = view.piece_low[index];
        self.high[l] = view.piece_high[index];
        view.evaluate(x, u, piece)
    }
}

/// Bit l set where `flags[l]`: eight flags (bytes 0 or 1) at a time, by one multiplication
/// that gathers the low bit of each byte into the top byte.
#[inline(always)]
fn lane_mask(flags: &[bool; LANES]) -> u64 {
    const GATHER: u64 = 0x0102_0408_1020_4080;
    let mut mask = 0;
    for (c, chunk) in flags.chunks_exact(8).enumerate() {
        let bytes: [u8; 8] = std::array::from_fn(|j| u8::from(chunk[j]));
        // byte j times byte 7 − j of GATHER (2^j) lands on bit 56 + j; no two terms share a bit
        mask |= (u64::from_le_bytes(bytes).wrapping_mul(GATHER) >> 56) << (8 * c);
    }
    mask
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::gz::GzTable;

    fn tables() -> Vec<GzTable> {
        let uniform: Vec<f64> = (0..=60)
            .map(|k| f64::from(k) * 1.5f64.to_radians())
            .collect();
        let uneven = vec![0.0, 0.1, 0.25, 0.3, 0.5, 0.52, 0.8, 1.1];
        [uniform, uneven]
            .into_iter()
            .map(|angle| {
                let gz: Vec<f64> = angle.iter().map(|a| 0.8 * a.sin() * (1.2 - a)).collect();
                GzTable::new(&angle, &gz, 0.6, None).unwrap()
            })
            .collect()
    }

    /// Angles over the table and past it, with NaN, ±0 and every bucket edge.
    fn angles(table: &GzTable, seed: u64) -> [f64; LANES] {
        let mut state = seed;
        let edges: Vec<f64> = (0..=table.buckets())
            .map(|b| b as f64 * table.max_angle() / table.buckets() as f64)
            .chain(table.angle().iter().copied())
            .collect();
        std::array::from_fn(|l| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let r = (state >> 11) as f64 / (1u64 << 53) as f64;
            let edge = edges[(state >> 20) as usize % edges.len()];
            match l % 8 {
                0 if seed.is_multiple_of(3) => f64::NAN,
                1 => 1.5 * table.max_angle() * (2.0 * r - 1.0),
                2 => -0.0,
                3 => edge.next_down(),
                4 => -edge,
                5 => edge.next_up(),
                _ => 2.4 * r - 1.2,
            }
        })
    }

    /// Every lane gets `moment`'s bits at every angle, whatever it kept before.
    #[test]
    fn kept_moments_are_the_moments() {
        for table in tables() {
            let view = table.view();
            let mut pieces = LanePieces::default();
            for seed in 0..2000 {
                let x = angles(&table, seed);
                let mut out = [0.0; LANES];
                pieces.moments(&view, &x, &mut out);
                for l in 0..LANES {
                    let want = view.moment(x[l]);
                    assert!(
                        out[l].to_bits() == want.to_bits() || (out[l].is_nan() && want.is_nan()),
                        "x = {:e}: {:e} against {want:e}",
                        x[l],
                        out[l]
                    );
                }
            }
        }
    }

    /// The kept range is the one where `locate` returns the kept cubic, to the last float.
    #[test]
    fn a_cubic_holds_exactly_in_its_range() {
        for table in tables() {
            let view = table.view();
            for index in 0..2 * table.buckets() {
                let (low, high) = (view.piece_low[index], view.piece_high[index]);
                if low >= high {
                    continue; // the right cubic of a bucket without a knot
                }
                let w_to_x = |w: f64| w / view.inv_width;
                for w in [low, low.next_up(), high.next_down()] {
                    // the x whose w is this one, if there is one
                    let x = w_to_x(w);
                    if (x * view.inv_width) == w {
                        assert_eq!(view.locate(x).1, index, "w = {w:e}");
                    }
                }
                if high.is_finite() {
                    let x = w_to_x(high);
                    if x * view.inv_width == high {
                        assert_ne!(view.locate(x).1, index, "w = {high:e}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_lane_mask_has_one_bit_per_flag() {
        let mut flags = [false; LANES];
        for l in [0, 7, 8, 13, 31, 32, 63] {
            flags[l] = true;
        }
        let mask = lane_mask(&flags);
        for (l, &flag) in flags.iter().enumerate() {
            assert_eq!(mask >> l & 1 == 1, flag, "lane {l}");
        }
    }
}
