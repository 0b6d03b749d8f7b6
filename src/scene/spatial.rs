//! [`Grid`]: a uniform grid of square cells over the map, so that the searches around an agent
//! look only at the features near it, whatever the map's size.
//!
//! Each feature is filed under every cell its bounding box overlaps; a query returns every
//! feature whose box meets the query box, in map order, so a search that then applies its own
//! exact test to the candidates gives the same result as a scan over the whole map. A feature
//! whose box spans more than [`MAX_CELLS_PER_FEATURE`] cells (a degenerate or enormous polygon)
//! is kept in an overflow list that every query returns, so the index stays small and exact.

use std::collections::HashMap;

/// Side of a cell (m). The searches look up to about 55 m around an agent: four cells a side.
pub const CELL: f64 = 32.0;

/// Cells one feature may be filed under; a larger feature goes to the overflow list.
pub const MAX_CELLS_PER_FEATURE: u64 = 256;

/// An axis-aligned box `[min_x, min_y, max_x, max_y]`.
pub type Aabb = [f64; 4];

/// The box of `points` (empty → `None`).
pub fn bounding_box(points: impl IntoIterator<Item = [f64; 2]>) -> Option<Aabb> {
    let mut b: Option<Aabb> = None;
    for [x, y] in points {
        let e = b.get_or_insert([x, y, x, y]);
        e[0] = e[0].min(x);
        e[1] = e[1].min(y);
        e[2] = e[2].max(x);
        e[3] = e[3].max(y);
    }
    b
}

/// Whether two boxes share a point (boundaries included).
pub fn boxes_meet(a: &Aabb, b: &Aabb) -> bool {
    a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3]
}

fn cell_of(v: f64) -> i64 {
    // Finite map coordinates only (features with a non-finite number are left out before);
    // `as` saturates for coordinates beyond ±2^63 cells.
    (v / CELL).floor() as i64
}

/// Feature ids (indices into the caller's list) filed by cell.
#[derive(Clone, Debug, Default)]
pub struct Grid {
    cells: HashMap<(i64, i64), Vec<u32>>,
    /// Features too large to file by cell: returned by every query.
    overflow: Vec<u32>,
    /// Each feature's boxes (a polyline files one box per segment), for the exact box test.
    boxes: Vec<Vec<Aabb>>,
}

impl Grid {
    /// An empty grid.
    pub fn new() -> Self {
        Grid::default()
    }

    /// Files feature `id` (the next index: features are added in map order) under the cells of
    /// each of its `boxes`.
    pub fn add(&mut self, boxes: Vec<Aabb>) {
        let id = self.boxes.len() as u32;
        let cells = |b: &Aabb| {
            let (x0, y0, x1, y1) = (cell_of(b[0]), cell_of(b[1]), cell_of(b[2]), cell_of(b[3]));
            let n =
                (x1.saturating_sub(x0) as u64 + 1).saturating_mul(y1.saturating_sub(y0) as u64 + 1);
            (x0, y0, x1, y1, n)
        };
        let total: u64 = boxes
            .iter()
            .map(|b| cells(b).4)
            .fold(0, u64::saturating_add);
        if total > MAX_CELLS_PER_FEATURE {
            self.overflow.push(id);
        } else {
            for b in &boxes {
                let (x0, y0, x1, y1, _) = cells(b);
                for cx in x0..=x1 {
                    for cy in y0..=y1 {
                        let list = self.cells.entry((cx, cy)).or_default();
                        if list.last() != Some(&id) {
                            list.push(id);
                        }
                    }
                }
            }
        }
        self.boxes.push(boxes);
    }

    /// Files a polyline (one box per segment; a single point is a box of its own).
    pub fn add_polyline(&mut self, xy: &[[f64; 2]]) {
        let boxes = match xy {
            [] => Vec::new(),
            [p] => vec![[p[0], p[1], p[0], p[1]]],
            _ => xy
                .windows(2)
                .filter_map(|w| bounding_box(w.iter().copied()))
                .collect(),
        };
        self.add(boxes);
    }

    /// Files a polygon by its bounding box.
    pub fn add_polygon(&mut self, xy: &[[f64; 2]]) {
        self.add(bounding_box(xy.iter().copied()).into_iter().collect());
    }

    /// Every feature one of whose boxes meets `query`, ascending (map order).
    pub fn query(&self, query: &Aabb) -> Vec<usize> {
        let mut out: Vec<u32> = Vec::new();
        for cx in cell_of(query[0])..=cell_of(query[2]) {
            for cy in cell_of(query[1])..=cell_of(query[3]) {
                if let Some(list) = self.cells.get(&(cx, cy)) {
                    out.extend_from_slice(list);
                }
            }
        }
        out.extend_from_slice(&self.overflow);
        out.sort_unstable();
        out.dedup();
        out.retain(|&id| self.boxes[id as usize].iter().any(|b| boxes_meet(b, query)));
        out.into_iter().map(|id| id as usize).collect()
    }

    /// The features within `radius` of `p` by box (a superset of those within `radius` by
    /// distance), ascending.
    pub fn near(&self, p: [f64; 2], radius: f64) -> Vec<usize> {
        self.query(&[p[0] - radius, p[1] - radius, p[0] + radius, p[1] + radius])
    }

    /// Features filed.
    pub fn len(&self) -> usize {
        self.boxes.len()
    }

    /// Whether no feature is filed.
    pub fn is_empty(&self) -> bool {
        self.boxes.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: every feature with a box meeting the query.
    fn scan(features: &[Vec<[f64; 2]>], q: &Aabb) -> Vec<usize> {
        (0..features.len())
            .filter(|&i| {
                let f = &features[i];
                let boxes: Vec<Aabb> = if f.len() == 1 {
                    vec![[f[0][0], f[0][1], f[0][0], f[0][1]]]
                } else {
                    f.windows(2)
                        .filter_map(|w| bounding_box(w.iter().copied()))
                        .collect()
                };
                boxes.iter().any(|b| boxes_meet(b, q))
            })
            .collect()
    }

    #[test]
    fn queries_equal_a_scan_of_every_feature() {
        // A deterministic pseudo-random map: short polylines, single points, long diagonals
        // and one enormous segment (overflow), negative coordinates included.
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut features: Vec<Vec<[f64; 2]>> = Vec::new();
        for i in 0..400 {
            let (x, y) = (rnd() * 500.0, rnd() * 500.0);
            let n = 1 + i % 5;
            let step = if i % 7 == 0 { 60.0 } else { 3.0 };
            features.push(
                (0..n)
                    .map(|k| [x + k as f64 * step * rnd(), y + k as f64 * step])
                    .collect(),
            );
        }
        features.push(vec![[-1e5, -1e5], [1e5, 1e5]]);
        let mut grid = Grid::new();
        for f in &features {
            grid.add_polyline(f);
        }
        assert!(
            !grid.overflow.is_empty(),
            "the enormous segment must overflow"
        );
        for _ in 0..300 {
            let (x, y, r) = (rnd() * 600.0, rnd() * 600.0, rnd().abs() * 80.0);
            let q = [x - r, y - r, x + r, y + r];
            assert_eq!(grid.query(&q), scan(&features, &q), "query {q:?}");
        }
    }
}
