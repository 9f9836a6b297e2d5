//! Min/max decimation: a long series cut to a few thousand points for drawing, keeping the
//! lowest and the highest sample of every bucket so that a one-sample peak survives.
//!
//! Taking every n-th sample instead would drop a spike (a fin hitting its stop for one tick,
//! a depth excursion) whenever it falls between two kept samples; a pixel column shows the
//! range of the values under it, which is what the bucket's min and max draw.

/// `points` (in time order) cut to at most `max` points (`max` ≥ 4 to decimate at all):
/// the first and last points, and for each of `(max − 2) / 2` equal buckets its lowest and
/// highest finite sample, in their time order. Non-finite samples are left out. A series
/// no longer than `max` is returned as it is.
pub fn min_max(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    if points.len() <= max || max < 4 {
        return points.to_vec();
    }
    let buckets = (max - 2) / 2;
    let size = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(max);
    out.extend(points.first().copied());
    for chunk in points.chunks(size) {
        let finite = chunk.iter().enumerate().filter(|(_, p)| p.1.is_finite());
        let extremes = finite.fold(None, |acc: Option<((usize, f64), (usize, f64))>, (i, p)| {
            Some(match acc {
                None => ((i, p.1), (i, p.1)),
                Some((lo, hi)) => (
                    if p.1 < lo.1 { (i, p.1) } else { lo },
                    if p.1 > hi.1 { (i, p.1) } else { hi },
                ),
            })
        });
        if let Some(((lo, _), (hi, _))) = extremes {
            let (a, b) = (lo.min(hi), lo.max(hi));
            out.extend(chunk.get(a).copied());
            if b != a {
                out.extend(chunk.get(b).copied());
            }
        }
    }
    out.extend(points.last().copied());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(n: usize) -> Vec<(f64, f64)> {
        (0..n).map(|i| (i as f64 * 0.01, 0.0)).collect()
    }

    #[test]
    fn a_single_sample_peak_survives_decimation() {
        let mut points = flat(90_000);
        points[54_321].1 = 7.0;
        points[12_345].1 = -3.0;
        let out = min_max(&points, 2500);
        assert!(out.len() <= 2500, "{} points", out.len());
        assert!(out.contains(&points[54_321]));
        assert!(out.contains(&points[12_345]));
    }

    #[test]
    fn decimated_points_stay_in_time_order_from_first_to_last() {
        let points: Vec<(f64, f64)> = (0..10_001)
            .map(|i| (f64::from(i), (f64::from(i) * 0.37).sin()))
            .collect();
        let out = min_max(&points, 1000);
        assert!(out.len() <= 1000 && out.len() > 900);
        assert!(out.windows(2).all(|w| w[0].0 <= w[1].0));
        assert_eq!(out.first(), points.first());
        assert_eq!(out.last(), points.last());
    }

    #[test]
    fn a_short_series_is_left_as_it_is() {
        let points = flat(300);
        assert_eq!(min_max(&points, 2500), points);
    }

    #[test]
    fn non_finite_samples_are_not_kept_by_decimation() {
        let mut points = flat(10_000);
        points[500].1 = f64::NAN;
        points[501].1 = f64::INFINITY;
        let out = min_max(&points, 100);
        assert!(out.iter().all(|p| p.1.is_finite()));
    }
}
