//! Polyline geometry for the Lanelet2 conversion: Lanelet2's bound alignment, centre lines,
//! resampling and the crossing of a stop line with a lane.

/// A point (m).
pub(crate) type P3 = [f64; 3];

/// A budget of geometric work (point-to-segment evaluations) shared by a whole conversion, so
/// that a hostile file cannot make it run for hours; see
/// [`crate::limits::LANELET2_MAX_GEOMETRY_WORK`].
pub(crate) struct Budget {
    left: u64,
    /// Whether some work was refused (the caller then warns).
    pub exhausted: bool,
}

impl Budget {
    pub(crate) fn new(limit: u64) -> Self {
        Budget {
            left: limit,
            exhausted: false,
        }
    }

    /// Takes `n` units; false (and nothing taken) when fewer are left.
    pub(crate) fn take(&mut self, n: usize) -> bool {
        match self.left.checked_sub(n as u64) {
            Some(rest) => {
                self.left = rest;
                true
            }
            None => {
                self.exhausted = true;
                false
            }
        }
    }
}

fn sub2(a: P3, b: P3) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn cross2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn dist2(a: P3, b: P3) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn lerp(a: P3, b: P3, t: f64) -> P3 {
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

/// Whether `p` is strictly left of the directed segment `a → b`.
fn left_of(a: P3, b: P3, p: P3) -> bool {
    cross2(sub2(b, a), sub2(p, a)) > 0.0
}

/// Lanelet2's signed 2-d distance of `p` from `line` (`geometry::signedDistance`): the
/// distance to the nearest segment, positive when `p` is left of it. When the nearest point is
/// a segment's end vertex, the side is decided as Lanelet2 decides it there (the point is on
/// the other side when the next segment sees it so and the turn lies that way).
pub(crate) fn signed_distance(line: &[P3], p: P3) -> f64 {
    if line.len() < 2 {
        return line.first().map_or(f64::INFINITY, |&q| dist2(q, p));
    }
    let mut best = (f64::INFINITY, 0usize, 0.0f64);
    for i in 0..line.len() - 1 {
        let (a, b) = (line[i], line[i + 1]);
        let ab = sub2(b, a);
        let len2 = ab[0] * ab[0] + ab[1] * ab[1];
        let t = if len2 > 0.0 {
            ((sub2(p, a)[0] * ab[0] + sub2(p, a)[1] * ab[1]) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = dist2(lerp(a, b, t), p);
        if d < best.0 {
            best = (d, i, t);
        }
    }
    let (d, i, t) = best;
    let (a, b) = (line[i], line[i + 1]);
    let mut is_left = left_of(a, b, p);
    if t >= 1.0 && i + 2 < line.len() {
        let c = line[i + 2];
        if is_left != left_of(b, c, p) && is_left == left_of(a, b, c) {
            is_left = !is_left;
        }
    }
    if is_left { d } else { -d }
}

/// The point Lanelet2's `align` takes to stand for a bound: its middle vertex when it has more
/// than two, else the middle of its ends.
fn middle(line: &[P3]) -> P3 {
    if line.len() > 2 {
        line[line.len() / 2]
    } else {
        lerp(line[0], line[line.len() - 1], 0.5)
    }
}

/// Which bounds to invert, as Lanelet2's `geometry::align(left, right)`: the left one when the
/// right bound's middle is not right of it, then the right one when the (possibly inverted)
/// left bound's middle is not left of it.
pub(crate) fn align(left: &[P3], right: &[P3]) -> (bool, bool) {
    if (left.len() <= 1 && right.len() <= 1) || left.is_empty() || right.is_empty() {
        return (false, false);
    }
    // NaN counts as "not right of" (inverts), as Lanelet2's `!(d < 0)` does.
    let right_of_left = signed_distance(left, middle(right)) < 0.0;
    let invert_left = !right_of_left && left.len() > 1;
    let left_aligned: Vec<P3> = if invert_left {
        left.iter().rev().copied().collect()
    } else {
        left.to_vec()
    };
    let left_of_right = signed_distance(right, middle(&left_aligned)) > 0.0;
    let invert_right = !left_of_right && right.len() > 1;
    (invert_left, invert_right)
}

/// The length of a polyline (2-d).
pub(crate) fn length(line: &[P3]) -> f64 {
    line.windows(2).map(|w| dist2(w[0], w[1])).sum()
}

/// The point at arc length `s` along `line` (clamped to its ends); `cum` is the cumulative
/// length at each vertex.
fn at_length(line: &[P3], cum: &[f64], s: f64) -> P3 {
    let k = cum.partition_point(|&c| c <= s).clamp(1, line.len() - 1);
    let seg = cum[k] - cum[k - 1];
    let t = if seg > 0.0 {
        ((s - cum[k - 1]) / seg).clamp(0.0, 1.0)
    } else {
        0.0
    };
    lerp(line[k - 1], line[k], t)
}

fn cumulative(line: &[P3]) -> Vec<f64> {
    let mut cum = Vec::with_capacity(line.len());
    let mut s = 0.0;
    cum.push(0.0);
    for w in line.windows(2) {
        s += dist2(w[0], w[1]);
        cum.push(s);
    }
    cum
}

/// `n ≥ 2` points at equal arc-length fractions along `line` (ends included).
fn at_fractions(line: &[P3], n: usize) -> Vec<P3> {
    let cum = cumulative(line);
    let total = cum[cum.len() - 1];
    (0..n)
        .map(|i| at_length(line, &cum, total * i as f64 / (n - 1) as f64))
        .collect()
}

/// `line` resampled at equal spacing of at most `spacing` metres (ends kept; a line shorter
/// than `spacing` keeps its two ends).
pub(crate) fn resample(line: &[P3], spacing: f64) -> Vec<P3> {
    if line.len() < 2 {
        return line.to_vec();
    }
    let segments = ((length(line) / spacing).ceil() as usize).max(1);
    at_fractions(line, segments + 1)
}

/// The squared 2-d distance from `p` to the polyline `line` (≥ 1 point).
fn distance2_to(line: &[P3], p: P3) -> f64 {
    let mut best = f64::INFINITY;
    for w in line.windows(2) {
        let (a, b) = (w[0], w[1]);
        let ab = sub2(b, a);
        let ap = sub2(p, a);
        let len2 = ab[0] * ab[0] + ab[1] * ab[1];
        let t = if len2 > 0.0 {
            ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (dx, dy) = (ap[0] - t * ab[0], ap[1] - t * ab[1]);
        best = best.min(dx * dx + dy * dy);
    }
    best
}

/// Most root-finding steps for one centre point.
const MIDLINE_STEPS: usize = 60;

/// The point of the segment `p → q` (`p` on `left`, `q` on `right`) as far from `left` as from
/// `right`: the difference of the squared distances is negative at `p` and positive at `q`,
/// and regula falsi (Illinois variant, which keeps bisection's bracket) finds where it changes
/// sign, to a micrometre.
fn equidistant(left: &[P3], right: &[P3], p: P3, q: P3, budget: &mut Budget) -> P3 {
    let cost = left.len() + right.len();
    let mut f = |t: f64| {
        if !budget.take(cost) {
            return None;
        }
        let c = lerp(p, q, t);
        Some(distance2_to(left, c) - distance2_to(right, c))
    };
    let tolerance = 1e-6 / dist2(p, q).max(1e-6);
    let (mut lo, mut hi) = (0.0, 1.0);
    // Out of budget: the rung's middle (the equal-fraction midpoint).
    let fallback = lerp(p, q, 0.5);
    let (Some(mut f_lo), Some(mut f_hi)) = (f(lo), f(hi)) else {
        return fallback;
    };
    if !(f_lo < 0.0 && f_hi > 0.0) {
        return fallback;
    }
    let mut side = 0i8;
    for _ in 0..MIDLINE_STEPS {
        if hi - lo < tolerance {
            break;
        }
        let t = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        let t = if t > lo && t < hi { t } else { 0.5 * (lo + hi) };
        let Some(ft) = f(t) else {
            return lerp(p, q, 0.5 * (lo + hi));
        };
        if ft.abs() < 1e-12 {
            return lerp(p, q, t);
        }
        if ft < 0.0 {
            lo = t;
            f_lo = ft;
            if side == -1 {
                f_hi *= 0.5;
            }
            side = -1;
        } else {
            hi = t;
            f_hi = ft;
            if side == 1 {
                f_lo *= 0.5;
            }
            side = 1;
        }
    }
    lerp(p, q, 0.5 * (lo + hi))
}

/// The centre line of a lanelet from its aligned bounds, sampled every `spacing` metres at
/// most. It starts and ends at the midpoints of the bounds' end points (as Lanelet2's centre
/// line does). In between, the bounds are paired at equal fractions of their lengths, and on
/// each such rung the centre point is the one as far from the left bound as from the right
/// (the midline); the line through them is resampled.
pub(crate) fn centerline(left: &[P3], right: &[P3], spacing: f64, budget: &mut Budget) -> Vec<P3> {
    if left.is_empty() || right.is_empty() {
        return Vec::new();
    }
    let l = if left.len() == 1 {
        vec![left[0]; 2]
    } else {
        left.to_vec()
    };
    let r = if right.len() == 1 {
        vec![right[0]; 2]
    } else {
        right.to_vec()
    };
    let n = ((length(&l).max(length(&r)) / spacing).ceil() as usize).max(1) + 1;
    let (a, b) = (at_fractions(&l, n), at_fractions(&r, n));
    let last = n - 1;
    let mid: Vec<P3> = (0..n)
        .map(|k| {
            if k == 0 || k == last {
                lerp(a[k], b[k], 0.5)
            } else {
                equidistant(&l, &r, a[k], b[k], budget)
            }
        })
        .collect();
    resample(&mid, spacing)
}

/// The first crossing of `line` with `other` (2-d): the index of `line`'s segment and the
/// point, or none (also when the budget cannot pay for the search).
pub(crate) fn first_crossing(
    line: &[P3],
    other: &[P3],
    budget: &mut Budget,
) -> Option<(usize, P3)> {
    if !budget.take(line.len().saturating_mul(other.len())) {
        return None;
    }
    for i in 0..line.len().saturating_sub(1) {
        let (a, b) = (line[i], line[i + 1]);
        for j in 0..other.len().saturating_sub(1) {
            let (c, d) = (other[j], other[j + 1]);
            let r = sub2(b, a);
            let s = sub2(d, c);
            let denom = cross2(r, s);
            if denom == 0.0 {
                continue;
            }
            let ca = sub2(c, a);
            let t = cross2(ca, s) / denom;
            let u = cross2(ca, r) / denom;
            if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
                return Some((i, lerp(a, b, t)));
            }
        }
    }
    None
}

/// The 2-d bounding box `[min_x, min_y, max_x, max_y]` of `line`.
pub(crate) fn bbox(line: &[P3]) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in line {
        b[0] = b[0].min(p[0]);
        b[1] = b[1].min(p[1]);
        b[2] = b[2].max(p[0]);
        b[3] = b[3].max(p[1]);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_distance_is_positive_on_the_left() {
        let line = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0]];
        assert_eq!(signed_distance(&line, [5.0, 2.0, 0.0]), 2.0);
        assert_eq!(signed_distance(&line, [5.0, -3.0, 0.0]), -3.0);
    }

    #[test]
    fn align_inverts_a_reversed_right_bound_only() {
        let left = [[0.0, 3.0, 0.0], [5.0, 3.0, 0.0], [10.0, 3.0, 0.0]];
        let right_reversed = [[10.0, 0.0, 0.0], [5.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
        // Lanelet2: the right bound's middle (5, 0) is right of the left bound, so the left
        // stays; the left bound's middle (5, 3) is right of the reversed right bound, so the
        // right is inverted.
        assert_eq!(align(&left, &right_reversed), (false, true));
        let right = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0]];
        assert_eq!(align(&left, &right), (false, false));
        // Both stored against the direction the pair implies: the left one is inverted first.
        let left_rev: Vec<P3> = left.iter().rev().copied().collect();
        assert_eq!(align(&left_rev, &right), (true, false));
    }

    #[test]
    fn centerline_is_midway_and_half_a_metre_apart() {
        let left = [[0.0, 4.0, 0.0], [10.0, 4.0, 0.0]];
        let right = [[0.0, 0.0, 0.0], [3.0, 0.0, 0.0], [10.0, 0.0, 0.0]];
        let c = centerline(&left, &right, 0.5, &mut Budget::new(u64::MAX));
        assert_eq!(c.len(), 21);
        for (i, p) in c.iter().enumerate() {
            assert!(
                (p[0] - 0.5 * i as f64).abs() < 1e-9 && (p[1] - 2.0).abs() < 1e-9,
                "{p:?}"
            );
        }
    }

    #[test]
    fn without_budget_the_centre_line_is_the_equal_fraction_midpoints() {
        // Left bound straight at y = 4; right bound bent down to y = -2 at x = 2 and back: the
        // midline at x = 2 is y = 1, the equal-fraction midpoint (x = 2.24…) is elsewhere.
        let left = [[0.0, 4.0, 0.0], [10.0, 4.0, 0.0]];
        let right = [
            [0.0, 0.0, 0.0],
            [2.0, -2.0, 0.0],
            [4.0, 0.0, 0.0],
            [10.0, 0.0, 0.0],
        ];
        let mut budget = Budget::new(0);
        let poor = centerline(&left, &right, 0.5, &mut budget);
        assert!(budget.exhausted);
        let rich = centerline(&left, &right, 0.5, &mut Budget::new(u64::MAX));
        assert_ne!(poor, rich);
        let off = |c: &[P3]| {
            c.iter()
                .map(|&p| {
                    (signed_distance(&left, p).abs() - signed_distance(&right, p).abs()).abs()
                })
                .fold(0.0, f64::max)
        };
        assert!(off(&rich) < off(&poor));
    }

    #[test]
    fn crossing_and_resampling() {
        let lane = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0]];
        let stop = [[4.0, -2.0, 0.0], [4.0, 2.0, 0.0]];
        let b = &mut Budget::new(u64::MAX);
        let (i, p) = first_crossing(&lane, &stop, b).unwrap();
        assert_eq!(i, 0);
        assert!((p[0] - 4.0).abs() < 1e-12 && p[1].abs() < 1e-12);
        assert!(first_crossing(&lane, &[[20.0, -1.0, 0.0], [20.0, 1.0, 0.0]], b).is_none());
        assert!(first_crossing(&lane, &stop, &mut Budget::new(3)).is_none());
        assert_eq!(resample(&lane, 3.0).len(), 5);
    }
}
