//! The time grid of a fixed-step run.
//!
//! ```text
//! t_i = i·dt  for i < N,     t_N = t_end exactly
//! ```
//!
//! N steps: every one of length dt but the last, which runs from (N − 1)·dt to `t_end`. When
//! `t_end` is a multiple of dt (its remainder `t_end` − N·dt within 1e-9 of a step, plus the
//! rounding that N·dt itself may carry, 4·N·ε) the last step is a full one stretched or shrunk
//! by that remainder; otherwise it is the shorter step that is left. So `t_end = 1.0, dt = 0.1`
//! takes ten steps, `t_end = 1.05` eleven, `t_end = 1e6, dt = 0.99999` ends on 1e6 after a step
//! of 1e-4 s, and no run ever passes `t_end`. Times are `i·dt`, never accumulated sums.

use crate::error::{Result, RollError};

/// The most steps one run may take (2^53, where i·dt stops being exact in f64).
pub const MAX_STEPS: f64 = 9_007_199_254_740_992.0;

/// A checked grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeGrid {
    pub dt: f64,
    pub t_end: f64,
    /// Steps in all (0 when `t_end` = 0).
    pub steps: u64,
    /// The length of the last step, `t_end` − (N − 1)·dt.
    pub last_step: f64,
}

impl TimeGrid {
    pub fn new(t_end: f64, dt: f64) -> Result<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(RollError::InvalidStep { dt });
        }
        if !(t_end.is_finite() && t_end >= 0.0) {
            return Err(RollError::InvalidDuration { t_end });
        }
        let ratio = t_end / dt;
        if ratio >= MAX_STEPS {
            return Err(RollError::InvalidArgument {
                name: "t_end / dt",
                value: format!("{ratio:e}"),
                requirement: "more steps than one run can count (2^53): raise dt",
            });
        }
        if t_end == 0.0 {
            return Ok(Self {
                dt,
                t_end,
                steps: 0,
                last_step: 0.0,
            });
        }
        let nearest = ratio.round();
        let remainder = (-nearest).mul_add(dt, t_end);
        let slack = 4.0f64.mul_add(nearest * f64::EPSILON, 1e-9);
        let steps = if nearest >= 1.0 && remainder.abs() <= slack * dt {
            nearest
        } else {
            // full steps, then the shorter one left (at least one step)
            let mut full = ratio.floor();
            while full > 0.0 && (-full).mul_add(dt, t_end) <= 0.0 {
                full -= 1.0;
            }
            full + 1.0
        };
        let last_step = (1.0 - steps).mul_add(dt, t_end);
        Ok(Self {
            dt,
            t_end,
            steps: steps as u64,
            last_step,
        })
    }

    /// The time after step i (0 at i = 0), exactly `t_end` after the last.
    #[inline]
    #[must_use]
    pub fn time(&self, i: u64) -> f64 {
        if i >= self.steps {
            self.t_end
        } else {
            i as f64 * self.dt
        }
    }

    /// The length of step i (1-based).
    #[inline]
    #[must_use]
    pub fn step_length(&self, i: u64) -> f64 {
        if i >= self.steps {
            self.last_step
        } else {
            self.dt
        }
    }

    /// Points kept with every `keep_every`-th step: the start, each multiple, and the end.
    #[must_use]
    pub fn kept_points(&self, keep_every: u64) -> u64 {
        let steps = self.steps;
        1 + steps / keep_every + u64::from(!steps.is_multiple_of(keep_every))
    }

    /// The times of the kept points: 0, every keep_every-th step, and `t_end`.
    #[must_use]
    pub fn kept_times(&self, keep_every: u64) -> Vec<f64> {
        let mut times = vec![0.0; self.kept_points(keep_every) as usize];
        self.write_kept_times(keep_every, &mut times);
        times
    }

    /// [`Self::kept_times`] written into `out`, of [`Self::kept_points`] elements (an array the
    /// caller allocated, where a failed allocation is an error rather than an abort).
    pub fn write_kept_times(&self, keep_every: u64, out: &mut [f64]) {
        let steps = self.steps;
        let (last, every) = out.split_last_mut().expect("at least the start is kept");
        for (j, slot) in (0..).zip(every.iter_mut()) {
            *slot = self.time(j * keep_every);
        }
        *last = if steps.is_multiple_of(keep_every) {
            self.time(steps)
        } else {
            self.t_end
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_multiple_takes_whole_steps() {
        let grid = TimeGrid::new(1.0, 0.1).unwrap();
        assert_eq!(grid.steps, 10);
        assert_eq!(grid.time(10), 1.0);
        assert!((grid.last_step - 0.1).abs() < 1e-15);
        assert_eq!(TimeGrid::new(0.3, 0.1).unwrap().steps, 3);
    }

    #[test]
    fn partial_last_step_lands_on_t_end() {
        let grid = TimeGrid::new(1.05, 0.1).unwrap();
        assert_eq!(grid.steps, 11);
        assert!((grid.last_step - 0.05).abs() < 1e-12);
        assert_eq!(grid.time(11), 1.05);
        assert_eq!(grid.time(10), 1.0);
    }

    #[test]
    fn the_tolerance_is_relative_to_one_step() {
        // issue 8, item 4: 1e6 / 0.99999 = 1000010.0001 steps is not a multiple
        let grid = TimeGrid::new(1e6, 0.99999).unwrap();
        assert_eq!(grid.steps, 1_000_011);
        assert_eq!(grid.time(grid.steps), 1e6);
        assert!((grid.last_step - 1e-4).abs() < 1e-9, "{}", grid.last_step);
        assert!(grid.time(grid.steps - 1) < 1e6);
        // 10000.000995 / 1e-3 = 10000000.995 steps: ends on t_end, does not pass it
        let grid = TimeGrid::new(10_000.000_995, 1e-3).unwrap();
        assert_eq!(grid.steps, 10_000_001);
        assert!(
            (grid.last_step - 0.000_995).abs() < 1e-9,
            "{}",
            grid.last_step
        );
        assert!(grid.time(grid.steps - 1) <= 10_000.000_995);
        // the rounding of N·dt is not a remainder: 1e9 steps of 1e-3
        assert_eq!(TimeGrid::new(1e6, 1e-3).unwrap().steps, 1_000_000_000);
    }

    #[test]
    fn tiny_and_zero_durations() {
        let grid = TimeGrid::new(1e-12, 0.1).unwrap();
        assert_eq!((grid.steps, grid.last_step), (1, 1e-12));
        assert_eq!(TimeGrid::new(0.0, 0.1).unwrap().steps, 0);
        assert_eq!(TimeGrid::new(0.05, 0.1).unwrap().steps, 1);
    }

    #[test]
    fn kept_times_follow_the_grid() {
        let grid = TimeGrid::new(1.05, 0.1).unwrap();
        let times = grid.kept_times(4);
        assert_eq!(times.len() as u64, grid.kept_points(4));
        assert_eq!(times, [0.0, 0.4, 0.8, 1.05]);
    }

    #[test]
    fn bad_grids_are_refused() {
        for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                TimeGrid::new(1.0, dt),
                Err(RollError::InvalidStep { .. })
            ));
        }
        assert!(TimeGrid::new(-1.0, 0.1).is_err());
        assert!(TimeGrid::new(1e300, 1e-10).is_err());
    }
}
