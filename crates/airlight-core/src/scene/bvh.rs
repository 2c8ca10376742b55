//! Triangles and their bounding volume hierarchy.
//!
//! Build: binned surface-area heuristic (12 bins on the centroid bounds of
//! each node, traversal cost 1, intersection cost 1 per triangle), leaves of at
//! most [`MAX_LEAF`] triangles, depth capped at [`MAX_DEPTH`] so that traversal
//! needs a fixed stack of that size (a GPU port can use the same bound).
//! Children of a node are stored next to each other: an inner node's
//! `left_first` is its left child and `left_first + 1` its right child; a
//! leaf's `left_first` is its first triangle in [`Bvh::triangles`] (sorted so
//! that each leaf's triangles are contiguous) and `count` their number. So
//! the whole structure is two flat arrays, ready to copy to a GPU buffer.
//!
//! Ray-triangle test: Moeller-Trumbore in f64, hits with `t` in
//! `(t_min, t_max)`; a triangle of zero area is never hit.

use alloc::vec::Vec;

use crate::math::{self, Vec3};

/// Most triangles in one leaf.
pub const MAX_LEAF: usize = 4;
/// Deepest node (the root has depth 0); traversal stacks hold this many entries.
pub const MAX_DEPTH: usize = 48;
const BINS: usize = 12;

/// A triangle `v0, v0 + e1, v0 + e2`, tagged with the object it belongs to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    /// First vertex.
    pub v0: Vec3,
    /// Second vertex minus the first.
    pub e1: Vec3,
    /// Third vertex minus the first.
    pub e2: Vec3,
    /// Index of the owning object (for its albedo).
    pub object: u32,
}

impl Triangle {
    /// The triangle of vertices `v`, owned by object `object`.
    pub fn new(v: [Vec3; 3], object: u32) -> Self {
        Triangle {
            v0: v[0],
            e1: math::sub(v[1], v[0]),
            e2: math::sub(v[2], v[0]),
            object,
        }
    }
    /// The (unnormalised) geometric normal `e1 x e2`.
    pub fn normal(&self) -> Vec3 {
        math::cross(self.e1, self.e2)
    }
    fn bounds(&self) -> Aabb {
        let mut b = Aabb::EMPTY;
        b.grow(self.v0);
        b.grow(math::add(self.v0, self.e1));
        b.grow(math::add(self.v0, self.e2));
        b
    }
    fn centroid(&self) -> Vec3 {
        math::add(self.v0, math::scale(math::add(self.e1, self.e2), 1.0 / 3.0))
    }

    /// Moeller-Trumbore: `t` of the hit in `(t_min, t_max)`.
    #[inline]
    pub fn intersect(&self, o: Vec3, d: Vec3, t_min: f64, t_max: f64) -> Option<f64> {
        let p = math::cross(d, self.e2);
        let det = math::dot(self.e1, p);
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let inv = 1.0 / det;
        let s = math::sub(o, self.v0);
        let u = math::dot(s, p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = math::cross(s, self.e1);
        let v = math::dot(d, q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        let t = math::dot(self.e2, q) * inv;
        (t > t_min && t < t_max).then_some(t)
    }
}

/// An axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: Vec3,
    /// Upper corner.
    pub max: Vec3,
}

impl Aabb {
    /// The empty box (`min = +inf`, `max = -inf`): the identity of the union.
    pub const EMPTY: Aabb = Aabb {
        min: [f64::INFINITY; 3],
        max: [f64::NEG_INFINITY; 3],
    };
    fn grow(&mut self, p: Vec3) {
        for k in 0..3 {
            self.min[k] = self.min[k].min(p[k]);
            self.max[k] = self.max[k].max(p[k]);
        }
    }
    fn merge(&mut self, b: &Aabb) {
        for k in 0..3 {
            self.min[k] = self.min[k].min(b.min[k]);
            self.max[k] = self.max[k].max(b.max[k]);
        }
    }
    fn area(&self) -> f64 {
        let e = math::sub(self.max, self.min);
        if e[0] < 0.0 {
            return 0.0;
        }
        e[0] * e[1] + e[1] * e[2] + e[2] * e[0]
    }
    /// Entry distance of the ray into the box if it enters before `t_max`.
    #[inline]
    fn hit(&self, o: Vec3, inv_d: Vec3, t_min: f64, t_max: f64) -> Option<f64> {
        let (mut lo, mut hi) = (t_min, t_max);
        for k in 0..3 {
            if inv_d[k].is_infinite() {
                // Parallel to the slab: inside it (boundary included) or a miss.
                // (0 * inf would be NaN for an origin on the slab's plane.)
                if o[k] < self.min[k] || o[k] > self.max[k] {
                    return None;
                }
                continue;
            }
            let t0 = (self.min[k] - o[k]) * inv_d[k];
            let t1 = (self.max[k] - o[k]) * inv_d[k];
            lo = lo.max(t0.min(t1));
            hi = hi.min(t0.max(t1));
        }
        (lo <= hi).then_some(lo)
    }
}

/// A node of the flattened hierarchy (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BvhNode {
    /// The box around the node's triangles.
    pub bounds: Aabb,
    /// Inner node: index of the left child (the right is the next one).
    /// Leaf: index of the first triangle.
    pub left_first: u32,
    /// Number of triangles; 0 for an inner node.
    pub count: u32,
}

/// A bounding volume hierarchy over triangles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bvh {
    /// The nodes, root first.
    pub nodes: Vec<BvhNode>,
    /// The triangles, in leaf order.
    pub triangles: Vec<Triangle>,
}

impl Bvh {
    /// Builds the hierarchy (the triangles are reordered).
    pub fn build(mut triangles: Vec<Triangle>) -> Bvh {
        if triangles.is_empty() {
            return Bvh::default();
        }
        let bounds: Vec<Aabb> = triangles.iter().map(Triangle::bounds).collect();
        let centroids: Vec<Vec3> = triangles.iter().map(Triangle::centroid).collect();
        let mut order: Vec<u32> = (0..triangles.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * triangles.len() / MAX_LEAF + 1);
        nodes.push(BvhNode {
            bounds: Aabb::EMPTY,
            left_first: 0,
            count: triangles.len() as u32,
        });
        // (node, depth) still to split.
        let mut work: Vec<(usize, usize)> = alloc::vec![(0, 0)];
        while let Some((ni, depth)) = work.pop() {
            let (first, count) = (nodes[ni].left_first as usize, nodes[ni].count as usize);
            let items = &mut order[first..first + count];
            let mut nb = Aabb::EMPTY;
            let mut cb = Aabb::EMPTY;
            for &t in items.iter() {
                nb.merge(&bounds[t as usize]);
                cb.grow(centroids[t as usize]);
            }
            nodes[ni].bounds = nb;
            if count <= MAX_LEAF || depth >= MAX_DEPTH {
                continue;
            }
            let Some((axis, split)) = best_split(items, &bounds, &centroids, &cb, nb.area(), count) else {
                continue;
            };
            // Partition by bin index (the same rule as in best_split).
            let (lo, ext) = (cb.min[axis], cb.max[axis] - cb.min[axis]);
            let bin = |c: Vec3| (((c[axis] - lo) / ext * BINS as f64) as usize).min(BINS - 1);
            let mut i = 0;
            let mut j = items.len();
            while i < j {
                if bin(centroids[items[i] as usize]) < split {
                    i += 1;
                } else {
                    j -= 1;
                    items.swap(i, j);
                }
            }
            if i == 0 || i == count {
                continue;
            }
            let left = nodes.len();
            nodes.push(BvhNode {
                bounds: Aabb::EMPTY,
                left_first: first as u32,
                count: i as u32,
            });
            nodes.push(BvhNode {
                bounds: Aabb::EMPTY,
                left_first: (first + i) as u32,
                count: (count - i) as u32,
            });
            nodes[ni].left_first = left as u32;
            nodes[ni].count = 0;
            work.push((left, depth + 1));
            work.push((left + 1, depth + 1));
        }
        let mut sorted = Vec::with_capacity(triangles.len());
        for &t in &order {
            sorted.push(triangles[t as usize]);
        }
        triangles.clear();
        Bvh {
            nodes,
            triangles: sorted,
        }
    }

    /// The nearest hit in `(t_min, t_max)`: its `t` and triangle index.
    pub fn intersect(&self, o: Vec3, d: Vec3, t_min: f64, t_max: f64) -> Option<(f64, u32)> {
        self.traverse(o, d, t_min, t_max, false)
    }

    /// True when any triangle is hit in `(t_min, t_max)`.
    pub fn occluded(&self, o: Vec3, d: Vec3, t_min: f64, t_max: f64) -> bool {
        self.traverse(o, d, t_min, t_max, true).is_some()
    }

    fn traverse(&self, o: Vec3, d: Vec3, t_min: f64, mut t_max: f64, any: bool) -> Option<(f64, u32)> {
        if self.nodes.is_empty() {
            return None;
        }
        let inv = [1.0 / d[0], 1.0 / d[1], 1.0 / d[2]];
        let mut best = None;
        let mut stack = [0u32; MAX_DEPTH + 2];
        let mut sp = 0;
        self.nodes[0].bounds.hit(o, inv, t_min, t_max)?;
        let mut node = 0usize;
        loop {
            let n = &self.nodes[node];
            if n.count > 0 {
                let first = n.left_first as usize;
                for k in first..first + n.count as usize {
                    if let Some(t) = self.triangles[k].intersect(o, d, t_min, t_max) {
                        t_max = t;
                        best = Some((t, k as u32));
                        if any {
                            return best;
                        }
                    }
                }
            } else {
                let (a, b) = (n.left_first as usize, n.left_first as usize + 1);
                let ha = self.nodes[a].bounds.hit(o, inv, t_min, t_max);
                let hb = self.nodes[b].bounds.hit(o, inv, t_min, t_max);
                match (ha, hb) {
                    (Some(ta), Some(tb)) => {
                        let (near, far) = if ta <= tb { (a, b) } else { (b, a) };
                        stack[sp] = far as u32;
                        sp += 1;
                        node = near;
                        continue;
                    }
                    (Some(_), None) => {
                        node = a;
                        continue;
                    }
                    (None, Some(_)) => {
                        node = b;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // Pop the next node that the ray can still reach before t_max.
            loop {
                if sp == 0 {
                    return best;
                }
                sp -= 1;
                let c = stack[sp] as usize;
                if self.nodes[c].bounds.hit(o, inv, t_min, t_max).is_some() {
                    node = c;
                    break;
                }
            }
        }
    }
}

/// The best SAH split of `items` (axis, first bin of the right side), or
/// `None` when a leaf is cheaper or the centroids coincide.
fn best_split(
    items: &[u32],
    bounds: &[Aabb],
    centroids: &[Vec3],
    cb: &Aabb,
    parent_area: f64,
    count: usize,
) -> Option<(usize, usize)> {
    let mut best: Option<(f64, usize, usize)> = None;
    for axis in 0..3 {
        let (lo, ext) = (cb.min[axis], cb.max[axis] - cb.min[axis]);
        if !(ext > 0.0) {
            continue;
        }
        let mut bin_b = [Aabb::EMPTY; BINS];
        let mut bin_n = [0usize; BINS];
        for &t in items {
            let b = (((centroids[t as usize][axis] - lo) / ext * BINS as f64) as usize).min(BINS - 1);
            bin_b[b].merge(&bounds[t as usize]);
            bin_n[b] += 1;
        }
        // Sweep: area and count of the right side for each split.
        let mut right_a = [0.0; BINS];
        let mut right_n = [0usize; BINS];
        let (mut acc, mut n) = (Aabb::EMPTY, 0);
        for b in (1..BINS).rev() {
            acc.merge(&bin_b[b]);
            n += bin_n[b];
            right_a[b] = acc.area();
            right_n[b] = n;
        }
        let (mut acc, mut n) = (Aabb::EMPTY, 0);
        for s in 1..BINS {
            acc.merge(&bin_b[s - 1]);
            n += bin_n[s - 1];
            if n == 0 || right_n[s] == 0 {
                continue;
            }
            let cost = acc.area() * n as f64 + right_a[s] * right_n[s] as f64;
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, s));
            }
        }
    }
    let (cost, axis, s) = best?;
    // Leaf cost: count * parent_area; split cost: 1 traversal + children.
    if count <= 2 * MAX_LEAF && cost >= (count as f64 - 1.0) * parent_area {
        return None;
    }
    Some((axis, s))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic soup of small triangles.
    fn soup(n: usize) -> Vec<Triangle> {
        let mut r = crate::test_util::uniform(12345);
        (0..n)
            .map(|i| {
                let c = [r() * 10.0 - 5.0, r() * 10.0 - 5.0, r() * 10.0 - 5.0];
                let v = |c: Vec3, r: &mut dyn FnMut() -> f64| [c[0] + r() - 0.5, c[1] + r() - 0.5, c[2] + r() - 0.5];
                Triangle::new([v(c, &mut r), v(c, &mut r), v(c, &mut r)], i as u32)
            })
            .collect()
    }

    fn brute(tris: &[Triangle], o: Vec3, d: Vec3) -> Option<(f64, u32)> {
        let mut best: Option<(f64, u32)> = None;
        for t in tris {
            if let Some(h) = t.intersect(o, d, 0.0, f64::INFINITY) {
                if best.is_none_or(|(b, _)| h < b) {
                    best = Some((h, t.object));
                }
            }
        }
        best
    }

    #[test]
    fn bvh_agrees_with_brute_force() {
        let tris = soup(2000);
        let bvh = Bvh::build(tris.clone());
        assert_eq!(bvh.triangles.len(), tris.len());
        let mut hits = 0;
        for k in 0..500 {
            let a = k as f64 * 0.7;
            let o = [8.0 * math::cos(a), 3.0 * math::sin(1.3 * a), 8.0 * math::sin(a)];
            let d = math::normalize([-o[0] + math::sin(a * 3.1), -o[1], -o[2] + math::cos(a * 2.3)]).unwrap();
            let want = brute(&tris, o, d);
            let got = bvh
                .intersect(o, d, 0.0, f64::INFINITY)
                .map(|(t, i)| (t, bvh.triangles[i as usize].object));
            assert_eq!(want, got, "ray {k}");
            assert_eq!(want.is_some(), bvh.occluded(o, d, 0.0, f64::INFINITY));
            hits += want.is_some() as usize;
        }
        assert!(hits > 100);
    }

    #[test]
    fn leaves_are_small_and_cover_all_triangles() {
        let bvh = Bvh::build(soup(5000));
        let mut seen = 0;
        for n in &bvh.nodes {
            if n.count > 0 {
                seen += n.count as usize;
            }
        }
        assert_eq!(seen, 5000);
        let leaves = bvh.nodes.iter().filter(|n| n.count > 0).count();
        assert!(5000 / leaves <= MAX_LEAF, "mean leaf size {}", 5000 / leaves);
    }

    #[test]
    fn ray_in_the_plane_of_a_flat_box_still_hits() {
        // Triangles with z = 0 exactly, a ray with z = 0 and d_z = 0.
        let tris: Vec<Triangle> = (0..40)
            .map(|k| {
                let x = k as f64;
                Triangle::new([[x, -1.0, 0.0], [x, 1.0, 0.0], [x, 0.0, 1.0]], k)
            })
            .collect();
        let bvh = Bvh::build(tris);
        let h = bvh.intersect([-5.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0, f64::INFINITY);
        assert!(h.is_some());
    }

    #[test]
    fn coincident_triangles_make_one_leaf() {
        let t = Triangle::new([[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], 0);
        let bvh = Bvh::build(alloc::vec![t; 100]);
        assert_eq!(bvh.nodes.len(), 1);
        assert!(bvh.intersect([0.2, 0.2, -1.0], [0.0, 0.0, 1.0], 0.0, 10.0).is_some());
    }
}
