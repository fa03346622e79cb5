//! Discretisation error of a measured quantity from runs at three resolutions: the observed
//! order of convergence, the Richardson-extrapolated value and the grid convergence index
//! (Roache 1998, "Verification and Validation in Computational Science and Engineering";
//! the procedure of Celik et al. 2008, J. Fluids Eng. 130, 078001, adopted by ASME V&V 20).
//!
//! With `f1, f2, f3` the values on the finest, middle and coarsest resolution, spacings
//! `h1 < h2 < h3`, `r21 = h2/h1`, `r32 = h3/h2`, `e21 = f2 - f1`, `e32 = f3 - f2`:
//! - the observed order `p` solves `p ln r21 = ln(e32/e21) + q(p)` with
//!   `q(p) = ln((r21^p - 1)/(r32^p - 1))` (for a constant ratio `q = 0`:
//!   `p = ln(e32/e21)/ln r`), found here by bisection;
//! - the extrapolated value `f_ext = f1 + (f1 - f2)/(r21^p - 1)`;
//! - the fine-grid convergence index `GCI = 1.25 |(f1 - f2)/f1| / (r21^p - 1)`.
//!
//! A triple is monotone when `0 < e21/e32 < 1` (the differences shrink with the same
//! sign); otherwise it is oscillatory (`e21/e32 < 0`) or divergent (`e21/e32 >= 1`) and is
//! reported as such, with no order and no extrapolation forced onto it.

use serde::{Deserialize, Serialize};

/// The safety factor of the GCI for a study of three resolutions (Roache 1998).
pub const SAFETY_FACTOR: f64 = 1.25;

/// How the three values of a quantity behave with resolution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Behaviour {
    /// The differences shrink with one sign: order, extrapolation and GCI are given.
    Monotone,
    /// The differences change sign.
    Oscillatory,
    /// The differences do not shrink.
    Divergent,
    /// The three values are equal (to the last bit): nothing to extrapolate.
    Unchanged,
    /// A value is missing or not finite.
    Missing,
}

impl std::fmt::Display for Behaviour {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Behaviour::Monotone => "monotone",
            Behaviour::Oscillatory => "oscillatory",
            Behaviour::Divergent => "divergent",
            Behaviour::Unchanged => "unchanged",
            Behaviour::Missing => "missing",
        })
    }
}

/// The convergence statement of one quantity from three resolutions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    pub behaviour: Behaviour,
    /// Observed order of convergence (monotone triples only).
    pub order: Option<f64>,
    /// Richardson-extrapolated value (monotone triples; the value itself when unchanged).
    pub extrapolated: Option<f64>,
    /// Fine-grid convergence index, relative (monotone triples; 0 when unchanged).
    pub gci: Option<f64>,
}

/// Largest observed order searched for, and the step of the search for its bracket.
const MAX_ORDER: f64 = 30.0;

/// The observed order `p > 0` of a monotone triple with `ratio = e32/e21 > 1`: the root of
/// `ln(ratio) = p ln r21 + ln((r32^p - 1)/(r21^p - 1))` (the power law `f = F + C h^p`
/// through the three values), bracketed on a grid of `p` up to [`MAX_ORDER`] and refined
/// by bisection (the fixed-point iteration of the textbooks diverges for unequal ratios
/// whose `ln r32 > 2 ln r21`). `None` when there is no root below [`MAX_ORDER`].
fn observed_order(ratio: f64, r21: f64, r32: f64) -> Option<f64> {
    let target = ratio.ln();
    let model = |p: f64| p * r21.ln() + ((r32.powf(p) - 1.0) / (r21.powf(p) - 1.0)).ln();
    let gap = |p: f64| model(p) - target;
    let mut lo = 1e-6;
    let mut g_lo = gap(lo);
    let mut hi = None;
    let mut p = lo;
    while p < MAX_ORDER {
        p += 0.01;
        let g = gap(p);
        if g.is_finite() && g_lo.is_finite() && (g >= 0.0) != (g_lo >= 0.0) {
            hi = Some(p);
            break;
        }
        lo = p;
        g_lo = g;
    }
    let mut hi = hi?;
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if (gap(mid) >= 0.0) == (g_lo >= 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The estimate from the values `f = [f1, f2, f3]` (finest first) at the spacings
/// `h = [h1, h2, h3]` (any unit, `h1 < h2 < h3`).
pub fn estimate(f: [f64; 3], h: [f64; 3]) -> Estimate {
    let none = |behaviour| Estimate {
        behaviour,
        order: None,
        extrapolated: None,
        gci: None,
    };
    let finite = f.iter().chain(&h).all(|x| x.is_finite());
    if !(finite && h[0] > 0.0 && h[0] < h[1] && h[1] < h[2]) {
        return none(Behaviour::Missing);
    }
    let (e21, e32) = (f[1] - f[0], f[2] - f[1]);
    if e21 == 0.0 && e32 == 0.0 {
        return Estimate {
            behaviour: Behaviour::Unchanged,
            order: None,
            extrapolated: Some(f[0]),
            gci: Some(0.0),
        };
    }
    if e32 == 0.0 || e21 / e32 >= 1.0 {
        return none(Behaviour::Divergent);
    }
    if e21 == 0.0 {
        // the two finest agree exactly, the coarsest does not: converged to f1
        return Estimate {
            behaviour: Behaviour::Monotone,
            order: None,
            extrapolated: Some(f[0]),
            gci: Some(0.0),
        };
    }
    if e21 / e32 < 0.0 {
        return none(Behaviour::Oscillatory);
    }
    let (r21, r32) = (h[1] / h[0], h[2] / h[1]);
    let Some(p) = observed_order(e32 / e21, r21, r32) else {
        return none(Behaviour::Divergent);
    };
    let denom = r21.powf(p) - 1.0;
    if !(p.is_finite() && denom > 0.0) {
        return none(Behaviour::Divergent);
    }
    Estimate {
        behaviour: Behaviour::Monotone,
        order: Some(p),
        extrapolated: Some(f[0] + (f[0] - f[1]) / denom),
        gci: (f[0] != 0.0).then(|| SAFETY_FACTOR * ((f[0] - f[1]) / f[0]).abs() / denom),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values of an exact power law `f = F + C h^p`: the estimate returns `p` and `F`
    /// (to round-off) for constant and for unequal refinement ratios, and the GCI is the
    /// formula's.
    #[test]
    fn a_power_law_gives_back_its_order_and_limit() {
        for (big_f, c, p) in [(1.0, 0.3, 2.0), (-4.0, 2.5, 0.8), (10.0, -1.0, 1.3)] {
            for h in [[0.01, 0.02, 0.04], [0.01, 0.013, 0.03]] {
                let f = h.map(|x: f64| big_f + c * x.powf(p));
                let e = estimate(f, h);
                assert_eq!(e.behaviour, Behaviour::Monotone, "{f:?}");
                let order = e.order.unwrap();
                assert!((order - p).abs() < 1e-8, "order {order} vs {p}");
                let ext = e.extrapolated.unwrap();
                assert!((ext - big_f).abs() < 1e-9 * big_f.abs(), "{ext} vs {big_f}");
                let r = h[1] / h[0];
                let gci = SAFETY_FACTOR * ((f[0] - f[1]) / f[0]).abs() / (r.powf(p) - 1.0);
                assert!((e.gci.unwrap() - gci).abs() < 1e-9 * gci);
            }
        }
    }

    /// Differences that change sign, that grow, or values that are missing are reported as
    /// such, with nothing extrapolated; three equal values are unchanged.
    #[test]
    fn non_monotone_triples_are_reported_not_forced() {
        let h = [1.0, 2.0, 4.0];
        let e = estimate([1.0, 1.1, 1.05], h);
        assert_eq!(e.behaviour, Behaviour::Oscillatory);
        assert!(e.order.is_none() && e.extrapolated.is_none() && e.gci.is_none());
        assert_eq!(estimate([1.0, 1.2, 1.3], h).behaviour, Behaviour::Divergent);
        assert_eq!(estimate([1.0, 1.2, 1.2], h).behaviour, Behaviour::Divergent);
        assert_eq!(
            estimate([1.0, f64::NAN, 1.2], h).behaviour,
            Behaviour::Missing
        );
        assert_eq!(
            estimate([1.0, 1.1, 1.2], [1.0, 1.0, 2.0]).behaviour,
            Behaviour::Missing
        );
        let u = estimate([2.0; 3], h);
        assert_eq!(u.behaviour, Behaviour::Unchanged);
        assert_eq!((u.extrapolated, u.gci), (Some(2.0), Some(0.0)));
    }
}
