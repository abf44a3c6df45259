//! The cost of building one stage, estimated from the orders built, so that a build that would
//! be refused is refused before the work.
//!
//! ```text
//! f_n      the products of x_n's first Cauchy products and of |v0|·v_(n-1): known before x_n
//!          is built (its operands are), a lower bound of x_n's cost p_n
//! p̂_(n+1) = f_(n+1)·max(1, min(p_n/f_n, p_(n-1)/f_(n-1)))        the next order
//! p̂_m      = p̂_(n+1)·(m/(n+1))^γ,  γ = min(3, ln(f_(n+1)/f_(n-1)) / ln((n+1)/(n-1)))
//! P̂        = spent + Σ_(m = n+1 .. order-1) p̂_m
//! ```
//!
//! The cost of an order grows as a power of n (the terms of `x_n` grow as powers of n, times the
//! harmonics K for |v|·v), so the estimate extrapolates the last orders' growth, at most as n³.
//! A build is refused when P̂ exceeds [`MARGIN`] times the limit: measured on 54 builds of every
//! kind (polynomial and |v|·v damping, cubic and quintic restoring, forcing, over- and
//! critically damped, K = 7 to 301, up to order 12), against limits from 1/1000 to 3 times
//! their real cost, it refused no build that would have succeeded; builds ten times over the
//! limit were refused after at most a third of the limit's work (median 0.6 %), a hundred
//! times over after at most 6 % (GROWTH and MARGIN were chosen on the first 38). Builds with
//! waves (issue 9: 1 to 3 components, the Mathieu term, a separate R1, orders 5 to 10, 1.4e6 to
//! 7.5e7 products) estimated at most 1.54 times their real cost, hence MARGIN = 1.6 (it was
//! 1.5, which would have refused the 3-component build of order 5 under a limit within 3 % of
//! its cost); ten times over their limit they were refused after at most 19 % of its work.
//! While the terms of `x_n` shrink (the series falling below the pruning floor) the cost falls
//! too and no early refusal is made; the running count refuses at the limit itself.

/// The largest power of n the cost of an order is extrapolated with.
pub const GROWTH: f64 = 3.0;

/// A build is refused early when its estimated cost exceeds this multiple of the limit.
pub const MARGIN: f64 = 1.6;

/// What one stage has cost so far, order by order.
#[derive(Debug, Clone, Default)]
pub struct Ledger {
    /// `products[i]`: the products `x_(i+1)` took.
    pub products: Vec<u64>,
    /// `floors[i]`: the lower bound of them known before `x_(i+1)` was built.
    pub floors: Vec<u64>,
    /// `estimates[i]`: the estimated products of the whole build made before `x_(i+1)` was
    /// built (None while the terms shrank).
    pub estimates: Vec<Option<f64>>,
}

impl Ledger {
    /// The estimated products of a build to `order` terms when `x_1` ... `x_n` are built
    /// (`n` = the length of `products`), `x_(n+1)` costs at least `floor`, and `terms[k]` is the
    /// number of terms of `x_k`; None while the terms shrink.
    #[must_use]
    pub fn estimate(&self, order: usize, floor: u64, terms: &[usize]) -> Option<f64> {
        let n = self.products.len();
        if n >= 1 && terms[n] < terms[n - 1] {
            return None;
        }
        let spent: u64 = self.products.iter().sum();
        // The ratio of real cost to floor of the last two orders (`x_1`'s is special: 0 or 1).
        let ratio = (n.saturating_sub(2).max(1)..n)
            .filter(|&i| self.floors[i] > 0)
            .map(|i| self.products[i] as f64 / self.floors[i] as f64)
            .fold(f64::INFINITY, f64::min);
        let next = floor as f64
            * if ratio.is_finite() {
                ratio.max(1.0)
            } else {
                1.0
            };
        let n1 = (n + 1) as f64;
        let growth = if n >= 2 && floor > 0 && self.floors[n - 2] > 0 {
            let local = (floor as f64 / self.floors[n - 2] as f64).ln() / (n1 / (n1 - 2.0)).ln();
            local.clamp(0.0, GROWTH)
        } else {
            GROWTH
        };
        let rest: f64 = (n + 1..order)
            .map(|m| next * (m as f64 / n1).powf(growth))
            .sum();
        Some(spent as f64 + rest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extrapolates_the_last_orders_and_stands_aside_while_terms_shrink() {
        // Costs growing as n³ with a floor of half the cost: the estimate is the cost.
        let cost = |n: usize| (n * n * n) as u64 * 1000;
        let ledger = Ledger {
            products: (1..=4).map(cost).collect(),
            floors: (1..=4).map(|n| cost(n) / 2).collect(),
            estimates: Vec::new(),
        };
        let total: u64 = (1..10).map(cost).sum();
        let estimate = ledger
            .estimate(10, cost(5) / 2, &[2, 10, 20, 30, 40])
            .unwrap();
        assert!(
            (estimate / total as f64 - 1.0).abs() < 1e-12,
            "{estimate} {total}"
        );
        assert!(
            ledger
                .estimate(10, cost(5) / 2, &[2, 10, 20, 30, 25])
                .is_none()
        );
    }
}
