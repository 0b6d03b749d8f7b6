//! Small geometry helpers of the scene builder, each reproducing the float arithmetic of the
//! numpy / shapely call it replaces.

use std::f64::consts::PI;

/// `(a + π) mod 2π − π` in float64, with numpy's floored modulo.
pub fn wrap_to_pi_f64(a: f64) -> f64 {
    let tau = 2.0 * PI;
    let r = (a + PI) % tau;
    let r = if r < 0.0 { r + tau } else { r };
    r - PI
}

/// `(a + π) mod 2π − π` in float32 (numpy on a float32 array), with numpy's floored modulo.
pub fn wrap_to_pi_f32(a: f32) -> f32 {
    use std::f32::consts::{PI, TAU};
    let r = (a + PI) % TAU;
    let r = if r < 0.0 { r + TAU } else { r };
    r - PI
}

/// Heading of each point of a polyline: `atan2` towards the next point, the last point
/// repeating the one before; a single point gets 0.
pub fn polyline_headings(xy: &[[f64; 2]]) -> Vec<f64> {
    if xy.len() < 2 {
        return vec![0.0; xy.len()];
    }
    let mut headings: Vec<f64> = xy
        .windows(2)
        .map(|w| wrap_to_pi_f64((w[1][1] - w[0][1]).atan2(w[1][0] - w[0][0])))
        .collect();
    let last = headings[headings.len() - 1];
    headings.push(last);
    headings
}

/// numpy's `linspace(0, n, m, endpoint=False, dtype=int)[k]`: `floor(k * (n / m))` in float64.
pub fn resample_index(k: usize, n: usize, m: usize) -> usize {
    (k as f64 * (n as f64 / m as f64)).floor() as usize
}

/// Euclidean distance as numpy's `linalg.norm` over a 2-vector computes it.
pub fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
    (dx * dx + dy * dy).sqrt()
}

/// Index of the first minimum of `dist(p, q)` over `line` (numpy's `argmin`); `None` if empty.
pub fn nearest_index(p: [f64; 2], line: &[[f64; 2]]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, &q) in line.iter().enumerate() {
        let d = dist(p, q);
        if best.is_none_or(|(_, bd)| d < bd) {
            best = Some((i, d));
        }
    }
    best.map(|(i, _)| i)
}

/// Distance from `p` to segment `ab`, as GEOS computes it.
fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    if a == b {
        return dist(p, a);
    }
    let (bx, by) = (b[0] - a[0], b[1] - a[1]);
    let len2 = bx * bx + by * by;
    let r = ((p[0] - a[0]) * bx + (p[1] - a[1]) * by) / len2;
    if r <= 0.0 {
        return dist(p, a);
    }
    if r >= 1.0 {
        return dist(p, b);
    }
    let s = ((a[1] - p[1]) * bx - (a[0] - p[0]) * by) / len2;
    s.abs() * len2.sqrt()
}

/// Distance from `p` to a polyline of at least one point (shapely `LineString.distance`).
pub fn point_polyline_distance(p: [f64; 2], line: &[[f64; 2]]) -> f64 {
    match line {
        [] => f64::INFINITY,
        [q] => dist(p, *q),
        _ => line
            .windows(2)
            .map(|w| point_segment_distance(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min),
    }
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether `p`, known collinear with `ab`, lies within the segment's bounding box.
fn within_box(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// Whether closed segments `ab` and `cd` share a point.
fn segments_intersect(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let d1 = orient(c, d, a);
    let d2 = orient(c, d, b);
    let d3 = orient(a, b, c);
    let d4 = orient(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && within_box(c, d, a))
        || (d2 == 0.0 && within_box(c, d, b))
        || (d3 == 0.0 && within_box(a, b, c))
        || (d4 == 0.0 && within_box(a, b, d))
}

/// Even-odd point-in-polygon test (the ring is implicitly closed).
fn inside(p: [f64; 2], ring: &[[f64; 2]]) -> bool {
    let mut odd = false;
    let n = ring.len();
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                odd = !odd;
            }
        }
    }
    odd
}

/// Whether two simple polygons (rings, implicitly closed) share any point, boundaries
/// included — shapely's `intersects`.
pub fn polygons_intersect(p: &[[f64; 2]], q: &[[f64; 2]]) -> bool {
    if p.is_empty() || q.is_empty() {
        return false;
    }
    let edges = |r: &[[f64; 2]]| -> Vec<([f64; 2], [f64; 2])> {
        (0..r.len()).map(|i| (r[i], r[(i + 1) % r.len()])).collect()
    };
    let (ep, eq) = (edges(p), edges(q));
    if ep
        .iter()
        .any(|&(a, b)| eq.iter().any(|&(c, d)| segments_intersect(a, b, c, d)))
    {
        return true;
    }
    inside(p[0], q) || inside(q[0], p)
}

/// The ego-centric frame of agent 0 at the current step, with the reference's arithmetic:
/// positions rotated in float64 (shapely), headings and velocities in float32 (numpy).
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    cx: f32,
    cy: f32,
    heading: f32,
    rot_cos: f64,
    rot_sin: f64,
    vel_cos: f32,
    vel_sin: f32,
}

impl Frame {
    /// The frame centred on `(cx, cy)` with heading `heading` (float32 values, as stored).
    pub fn new(cx: f32, cy: f32, heading: f32) -> Self {
        // shapely's `rotate(geom, -heading, use_radians=True)`: math.cos/sin in float64, with
        // values under 2.5e-16 snapped to zero.
        let (mut rot_sin, mut rot_cos) = (-(heading as f64)).sin_cos();
        if rot_cos.abs() < 2.5e-16 {
            rot_cos = 0.0;
        }
        if rot_sin.abs() < 2.5e-16 {
            rot_sin = 0.0;
        }
        Frame {
            cx,
            cy,
            heading,
            rot_cos,
            rot_sin,
            vel_cos: heading.cos(),
            vel_sin: heading.sin(),
        }
    }

    /// A global point → frame, each coordinate zeroed where its raw value is exactly 0.
    pub fn position(&self, x: f32, y: f32) -> (f32, f32) {
        let dx = x as f64 - self.cx as f64;
        let dy = y as f64 - self.cy as f64;
        let px = self.rot_cos * dx - self.rot_sin * dy;
        let py = self.rot_sin * dx + self.rot_cos * dy;
        (
            if x == 0.0 { 0.0 } else { px as f32 },
            if y == 0.0 { 0.0 } else { py as f32 },
        )
    }

    /// A global heading → frame (not masked).
    pub fn heading(&self, h: f32) -> f32 {
        wrap_to_pi_f32(h - self.heading)
    }

    /// A global heading → frame, zeroed where the raw value is exactly 0.
    pub fn heading_masked(&self, h: f32) -> f32 {
        if h == 0.0 { 0.0 } else { self.heading(h) }
    }

    /// A global velocity → frame, each component zeroed where its raw value is exactly 0.
    pub fn velocity(&self, vx: f32, vy: f32) -> (f32, f32) {
        let rx = vx * self.vel_cos + vy * self.vel_sin;
        let ry = vy * self.vel_cos - vx * self.vel_sin;
        (
            if vx == 0.0 { 0.0 } else { rx },
            if vy == 0.0 { 0.0 } else { ry },
        )
    }

    /// Normalizes columns 0..5 (x, y, heading, vx, vy) of each row of width `width`, in place.
    pub fn agent_rows(&self, rows: &mut [f32], width: usize) {
        for row in rows.chunks_exact_mut(width) {
            let (x, y) = self.position(row[0], row[1]);
            let (vx, vy) = self.velocity(row[3], row[4]);
            row[0] = x;
            row[1] = y;
            row[2] = self.heading_masked(row[2]);
            row[3] = vx;
            row[4] = vy;
        }
    }
}
