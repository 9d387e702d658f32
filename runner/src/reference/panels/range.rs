//! The span of a set of values, as the panels' axes take it (and the exact solutions are
//! sampled over it).

/// The smallest and largest finite value (`(0, 0)` if there is none).
pub fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo <= hi {
        (lo, hi)
    } else {
        (0.0, 0.0)
    }
}

/// Smallest half-width of an axis: plotters' tick placement breaks down on ranges near the
/// f64 round-off of 1 (momenta of a periodic box, ~1e-16, spilled out of their panel), so
/// round-off-sized data is drawn on a ±1e-13 axis, where it reads as zero.
const MIN_HALF_WIDTH: f64 = 1e-13;

/// `(lo, hi)` widened by `margin` of its span, or to a visible width if it is (nearly) a point.
pub fn padded((lo, hi): (f64, f64), margin: f64) -> (f64, f64) {
    let scale = lo.abs().max(hi.abs());
    let span = hi - lo;
    let mid = 0.5 * (lo + hi);
    if span <= 1e-12 * scale || span == 0.0 {
        let half = if scale > 0.0 { 0.05 * scale } else { 1.0 };
        let half = half.max(MIN_HALF_WIDTH);
        return (mid - half, mid + half);
    }
    let half = (0.5 + margin) * span;
    if half < MIN_HALF_WIDTH {
        // Centred on 0 when the data is round-off about it, so the middle tick reads 0.
        let mid = if mid.abs() < MIN_HALF_WIDTH { 0.0 } else { mid };
        return (mid - MIN_HALF_WIDTH, mid + MIN_HALF_WIDTH);
    }
    (lo - margin * span, hi + margin * span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_skip_what_is_not_finite() {
        assert_eq!(bounds([2.0, f64::NAN, -1.0].into_iter()), (-1.0, 2.0));
        assert_eq!(bounds(std::iter::empty()), (0.0, 0.0));
    }

    #[test]
    fn padding_widens_by_the_margin_or_to_a_visible_width() {
        assert_eq!(padded((0.0, 10.0), 0.1), (-1.0, 11.0));
        assert_eq!(padded((0.0, 10.0), 0.0), (0.0, 10.0));
        assert_eq!(padded((0.0, 0.0), 0.1), (-1.0, 1.0));
        assert_eq!(padded((1e-16, 2e-16), 0.0), (-1e-13, 1e-13));
    }
}
