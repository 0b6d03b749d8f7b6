//! Oriented-box overlap for the overlap rate.
//!
//! Waymo intersects the two boxes as convex polygons and counts an overlap when the
//! intersection's area is positive, so boxes that only touch (along an edge or at a corner)
//! do not overlap. We clip one rectangle by the other's edges (both convex and
//! counter-clockwise) and apply the same test.

/// A rectangle: centre, heading of its length axis, length and width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientedBox {
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Heading of the length axis (rad).
    pub heading: f64,
    /// Extent along the heading (m). Only its magnitude matters.
    pub length: f64,
    /// Extent across the heading (m). Only its magnitude matters.
    pub width: f64,
}

type Point = [f64; 2];

fn cross(o: Point, a: Point, b: Point) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Signed area (positive when counter-clockwise), by the shoelace formula.
fn polygon_area(points: &[Point]) -> f64 {
    let n = points.len();
    let twice: f64 = (0..n)
        .map(|i| {
            let (p, q) = (points[i], points[(i + 1) % n]);
            p[0] * q[1] - q[0] * p[1]
        })
        .sum();
    twice / 2.0
}

/// Keeps the part of `subject` on the left of the directed line `a → b` (points on the line
/// are kept).
fn clip_by_edge(subject: &[Point], a: Point, b: Point) -> Vec<Point> {
    let n = subject.len();
    let mut out = Vec::with_capacity(n + 1);
    for i in 0..n {
        let (prev, cur) = (subject[(i + n - 1) % n], subject[i]);
        let (side_prev, side_cur) = (cross(a, b, prev), cross(a, b, cur));
        let crossing = || {
            let t = side_prev / (side_prev - side_cur);
            [
                prev[0] + t * (cur[0] - prev[0]),
                prev[1] + t * (cur[1] - prev[1]),
            ]
        };
        if side_cur >= 0.0 {
            if side_prev < 0.0 {
                out.push(crossing());
            }
            out.push(cur);
        } else if side_prev >= 0.0 {
            out.push(crossing());
        }
    }
    out
}

impl OrientedBox {
    /// The four corners, counter-clockwise from the rear right one.
    pub fn corners(&self) -> [Point; 4] {
        let (sin, cos) = self.heading.sin_cos();
        let (hl, hw) = (self.length.abs() / 2.0, self.width.abs() / 2.0);
        let along = [cos * hl, sin * hl];
        let across = [-sin * hw, cos * hw];
        let corner = |l: f64, w: f64| {
            [
                self.x + l * along[0] + w * across[0],
                self.y + l * along[1] + w * across[1],
            ]
        };
        [
            corner(-1.0, -1.0),
            corner(1.0, -1.0),
            corner(1.0, 1.0),
            corner(-1.0, 1.0),
        ]
    }

    /// Axis-aligned bounds: (min x, min y, max x, max y).
    fn bounds(&self) -> [f64; 4] {
        let c = self.corners();
        let mut b = [c[0][0], c[0][1], c[0][0], c[0][1]];
        for p in &c[1..] {
            b = [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[0]),
                b[3].max(p[1]),
            ];
        }
        b
    }

    /// Area of the intersection of the two rectangles (m²).
    pub fn intersection_area(&self, other: &OrientedBox) -> f64 {
        let clip = other.corners();
        let mut polygon = self.corners().to_vec();
        for i in 0..4 {
            polygon = clip_by_edge(&polygon, clip[i], clip[(i + 1) % 4]);
            if polygon.len() < 3 {
                return 0.0;
            }
        }
        polygon_area(&polygon).max(0.0)
    }

    /// Whether the boxes overlap: their bounds meet and the intersection has positive area.
    pub fn overlaps(&self, other: &OrientedBox) -> bool {
        let (a, b) = (self.bounds(), other.bounds());
        let bounds_meet = a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3];
        bounds_meet && self.intersection_area(other) > 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bx(x: f64, y: f64, heading: f64, length: f64, width: f64) -> OrientedBox {
        OrientedBox {
            x,
            y,
            heading,
            length,
            width,
        }
    }

    #[test]
    fn corners_are_counter_clockwise() {
        let c = bx(1.0, 2.0, 0.0, 4.0, 2.0).corners();
        assert_eq!(c, [[-1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [-1.0, 3.0]]);
        assert_eq!(polygon_area(&c), 8.0);
    }

    #[test]
    fn partial_overlap_of_axis_aligned_boxes() {
        // [0, 4] × [0, 2] and [3, 5] × [1, 2]: the intersection is [3, 4] × [1, 2], area 1.
        let a = bx(2.0, 1.0, 0.0, 4.0, 2.0);
        let b = bx(4.0, 1.5, 0.0, 2.0, 1.0);
        assert_eq!(a.intersection_area(&b), 1.0);
        assert_eq!(b.intersection_area(&a), 1.0);
        assert!(a.overlaps(&b));
    }

    #[test]
    fn containment() {
        // A 1 × 1 box inside a 4 × 4 box: the intersection is the small box.
        let a = bx(0.0, 0.0, 0.3, 4.0, 4.0);
        let b = bx(0.2, -0.1, 1.0, 1.0, 1.0);
        assert!((a.intersection_area(&b) - 1.0).abs() < 1e-12);
        assert!((b.intersection_area(&a) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn crossing_boxes() {
        // A 4 × 1 box along x and one along y, same centre: a plus sign whose middle is a
        // 1 × 1 square.
        let a = bx(0.0, 0.0, 0.0, 4.0, 1.0);
        let b = bx(0.0, 0.0, std::f64::consts::FRAC_PI_2, 4.0, 1.0);
        assert!((a.intersection_area(&b) - 1.0).abs() < 1e-12);
        assert!(a.overlaps(&b));
        // The 2 × 2 square and the same square turned by 45° (|x| + |y| ≤ √2): the square
        // minus four corner triangles with legs 2 − √2, i.e. 4 − 2(2 − √2)² = 8√2 − 8.
        let square = bx(0.0, 0.0, 0.0, 2.0, 2.0);
        let diamond = bx(0.0, 0.0, std::f64::consts::FRAC_PI_4, 2.0, 2.0);
        let expected = 8.0 * 2f64.sqrt() - 8.0;
        assert!((square.intersection_area(&diamond) - expected).abs() < 1e-12);
        assert!((diamond.intersection_area(&square) - expected).abs() < 1e-12);
    }

    #[test]
    fn touching_boxes_do_not_overlap() {
        // [0, 2] × [0, 1] and [2, 4] × [0, 1] share the edge x = 2: area 0.
        let a = bx(1.0, 0.5, 0.0, 2.0, 1.0);
        let edge = bx(3.0, 0.5, 0.0, 2.0, 1.0);
        assert_eq!(a.intersection_area(&edge), 0.0);
        assert!(!a.overlaps(&edge));
        assert!(!edge.overlaps(&a));
        // [2, 4] × [1, 2] meets it at the corner (2, 1) only.
        let corner = bx(3.0, 1.5, 0.0, 2.0, 1.0);
        assert!(!a.overlaps(&corner));
        // Moved 1 cm into it, it overlaps: [1.99, 2] × [0, 1] → 0.01 m².
        let into = bx(2.99, 0.5, 0.0, 2.0, 1.0);
        assert!((a.intersection_area(&into) - 0.01).abs() < 1e-12);
        assert!(a.overlaps(&into));
    }

    #[test]
    fn separate_boxes_miss() {
        // Bounds apart.
        let a = bx(0.0, 0.0, 0.0, 2.0, 2.0);
        assert!(!a.overlaps(&bx(5.0, 0.0, 0.0, 2.0, 2.0)));
        // Bounds meet but the boxes do not: a long thin box along the line x + y = 4.
        let thin = bx(2.0, 2.0, -std::f64::consts::FRAC_PI_4, 4.0, 0.2);
        // Its axis is at distance (4 − 2)/√2 ≈ 1.41 from the square's nearest point, the
        // corner (1, 1); half its width is 0.1, so it misses, although its bounds (about
        // [0.52, 3.48]²) cover that corner.
        assert!(a.bounds()[2] >= thin.bounds()[0] && a.bounds()[3] >= thin.bounds()[1]);
        assert_eq!(a.intersection_area(&thin), 0.0);
        assert!(!a.overlaps(&thin));
    }

    #[test]
    fn zero_size_never_overlaps() {
        let a = bx(0.0, 0.0, 0.0, 2.0, 2.0);
        assert!(!a.overlaps(&bx(0.0, 0.0, 0.0, 0.0, 1.0)));
        assert!(!bx(0.0, 0.0, 0.0, 1.0, 0.0).overlaps(&a));
    }

    #[test]
    fn size_sign_does_not_matter() {
        let a = bx(0.0, 0.0, 0.0, 2.0, 2.0);
        let b = bx(1.0, 0.0, 0.0, -2.0, -2.0);
        assert_eq!(a.intersection_area(&b), 2.0);
    }
}
