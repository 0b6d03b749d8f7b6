//! [`NearestIndex`]: the first nearest point of a polyline to a query point, exactly as the
//! brute-force [`nearest_index`] finds it, in about logarithmic time.
//!
//! The index is a k-d tree over the polyline's points. A search visits the nodes nearest first
//! and skips a node when no point in its bounding box can beat the best point found so far.
//!
//! # Why the result is the brute force's, ties included
//!
//! [`nearest_index`] returns the smallest index `i` among the points whose computed distance
//! `d_i = dist(p, q_i)` is smallest: the minimum of `(d_i, i)` in lexicographic order (with
//! finite coordinates no `d_i` is NaN, so `<` is a total order on them). The search computes
//! `d_i` with the same function and keeps the lexicographic minimum of the points it visits,
//! so it returns the same point provided it never skips a point that could be that minimum.
//! It skips a node only when `bound > d_best`, or `bound == d_best` and every index in the node
//! is above the best index, where `bound = dist(p, c)` and `c` is `p` clamped into the node's
//! bounding box. For every point `q` in the box, `|fl(p.x − c.x)| ≤ |fl(p.x − q.x)|` (the
//! difference is 0 when `p.x` is inside the box's x-range, and otherwise rounding is monotone
//! and `c.x` is the box edge between `p.x` and `q.x`), likewise for y; squaring, adding and
//! `sqrt` are monotone in IEEE arithmetic too, so `bound ≤ d_q` for every `q` in the node. A
//! skipped node therefore holds only points whose `(d_q, index)` is above the best one.
//!
//! Non-finite coordinates (which the builder's rules leave out before this point) fall back to
//! the brute force.

use super::geometry::{dist, nearest_index};

/// Points per leaf.
const LEAF: usize = 8;

#[derive(Clone, Debug)]
struct Node {
    lo: [f64; 2],
    hi: [f64; 2],
    /// Smallest point index in the node.
    min_index: usize,
    /// The node's points: `points[start..end]`.
    start: usize,
    end: usize,
    /// Children (indices into `nodes`), none for a leaf.
    children: Option<(usize, usize)>,
}

/// A k-d tree over a polyline's points for exact first-nearest-point queries.
#[derive(Clone, Debug)]
pub struct NearestIndex {
    /// The points with their original indices, in tree order.
    points: Vec<([f64; 2], usize)>,
    nodes: Vec<Node>,
    /// The original points, when a coordinate is not finite (brute force then).
    brute: Option<Vec<[f64; 2]>>,
}

impl NearestIndex {
    /// Indexes `line`.
    pub fn new(line: &[[f64; 2]]) -> Self {
        if !line.iter().flatten().all(|v| v.is_finite()) {
            return NearestIndex {
                points: Vec::new(),
                nodes: Vec::new(),
                brute: Some(line.to_vec()),
            };
        }
        let mut index = NearestIndex {
            points: line.iter().copied().zip(0..).collect(),
            nodes: Vec::new(),
            brute: None,
        };
        if !line.is_empty() {
            index.build(0, line.len());
        }
        index
    }

    /// Builds the node over `points[start..end]` (non-empty) and returns its index.
    fn build(&mut self, start: usize, end: usize) -> usize {
        let slice = &mut self.points[start..end];
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut min_index = usize::MAX;
        for &(q, i) in slice.iter() {
            for d in 0..2 {
                lo[d] = lo[d].min(q[d]);
                hi[d] = hi[d].max(q[d]);
            }
            min_index = min_index.min(i);
        }
        let id = self.nodes.len();
        self.nodes.push(Node {
            lo,
            hi,
            min_index,
            start,
            end,
            children: None,
        });
        if end - start > LEAF {
            let axis = usize::from(hi[1] - lo[1] > hi[0] - lo[0]);
            let mid = (end - start) / 2;
            slice.select_nth_unstable_by(mid, |a, b| a.0[axis].total_cmp(&b.0[axis]));
            let left = self.build(start, start + mid);
            let right = self.build(start + mid, end);
            self.nodes[id].children = Some((left, right));
        }
        id
    }

    /// The lower bound of `dist(p, q)` over the node's box (see the module docs).
    fn bound(node: &Node, p: [f64; 2]) -> f64 {
        let c = [
            p[0].max(node.lo[0]).min(node.hi[0]),
            p[1].max(node.lo[1]).min(node.hi[1]),
        ];
        dist(p, c)
    }

    /// The index of the first nearest point to `p` ([`nearest_index`]'s answer); `None` for an
    /// empty polyline. Adds the distances computed (points and boxes) to `work`.
    pub fn nearest(&self, p: [f64; 2], work: &mut u64) -> Option<usize> {
        if let Some(line) = &self.brute {
            *work += line.len() as u64;
            return nearest_index(p, line);
        }
        if !(p[0].is_finite() && p[1].is_finite()) {
            *work += self.points.len() as u64;
            let line: Vec<[f64; 2]> = {
                let mut v = vec![[0.0; 2]; self.points.len()];
                for &(q, i) in &self.points {
                    v[i] = q;
                }
                v
            };
            return nearest_index(p, &line);
        }
        let root = self.nodes.first()?;
        let mut best: Option<(f64, usize)> = None;
        let mut stack: Vec<(usize, f64)> = vec![(0, Self::bound(root, p))];
        *work += 1;
        while let Some((id, bound)) = stack.pop() {
            let node = &self.nodes[id];
            if let Some((bd, bi)) = best
                && (bound > bd || (bound == bd && node.min_index > bi))
            {
                continue;
            }
            match node.children {
                None => {
                    for &(q, i) in &self.points[node.start..node.end] {
                        let d = dist(p, q);
                        if best.is_none_or(|(bd, bi)| d < bd || (d == bd && i < bi)) {
                            best = Some((d, i));
                        }
                    }
                    *work += (node.end - node.start) as u64;
                }
                Some((a, b)) => {
                    let (ba, bb) = (
                        Self::bound(&self.nodes[a], p),
                        Self::bound(&self.nodes[b], p),
                    );
                    *work += 2;
                    // The nearer child is searched first (pushed last).
                    if ba <= bb {
                        stack.push((b, bb));
                        stack.push((a, ba));
                    } else {
                        stack.push((a, ba));
                        stack.push((b, bb));
                    }
                }
            }
        }
        best.map(|(_, i)| i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift), so the test needs no dependency.
    fn rng(seed: &mut u64) -> u64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        *seed
    }

    #[test]
    fn matches_the_brute_force_including_ties() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        for case in 0..300 {
            let n = (rng(&mut seed) % 200) as usize;
            // Coarse grids make many exact ties and duplicates; fine ones, few.
            let scale = [1.0, 0.5, 1e-3, 37.25][case % 4];
            let coord = |seed: &mut u64| ((rng(seed) % 21) as f64 - 10.0) * scale;
            let line: Vec<[f64; 2]> = (0..n)
                .map(|_| [coord(&mut seed), coord(&mut seed)])
                .collect();
            let index = NearestIndex::new(&line);
            for _ in 0..50 {
                let p = [coord(&mut seed) * 1.3, coord(&mut seed) * 0.7];
                let mut work = 0;
                assert_eq!(
                    index.nearest(p, &mut work),
                    nearest_index(p, &line),
                    "case {case}, p = {p:?}"
                );
            }
        }
    }

    #[test]
    fn a_long_straight_line_needs_little_work() {
        let line: Vec<[f64; 2]> = (0..200_000).map(|i| [i as f64 * 0.5, 0.0]).collect();
        let index = NearestIndex::new(&line);
        let mut work = 0;
        for k in (0..200_000).step_by(1000) {
            let p = [k as f64 * 0.5 + 0.1, 3.0];
            assert_eq!(index.nearest(p, &mut work), Some(k));
        }
        assert!(work < 200 * 500, "work {work}");
    }

    #[test]
    fn non_finite_input_falls_back_to_the_brute_force() {
        let line = [[0.0, 0.0], [f64::NAN, 1.0], [2.0, 2.0]];
        let mut work = 0;
        let index = NearestIndex::new(&line);
        assert_eq!(
            index.nearest([2.0, 2.1], &mut work),
            nearest_index([2.0, 2.1], &line)
        );
        let index = NearestIndex::new(&[[0.0, 0.0], [1.0, 1.0]]);
        assert_eq!(
            index.nearest([f64::NAN, 0.0], &mut work),
            nearest_index([f64::NAN, 0.0], &[[0.0, 0.0], [1.0, 1.0]])
        );
    }
}
