// shadow: volumetric shadows in the air-light pass (airlight-core's
// scene/shadow, in f32): the lit part of a camera segment [s, t1] for a
// light at l is the segment minus the union of the occluded intervals of
// the scene's planes, spheres and triangles (boxes and meshes are the
// BVH's triangles), each in closed form:
//   plane:    the far side from the light, a + b t <= 0 (plane.rs);
//   sphere:   (tangent cone from l beyond the plane of tangency) union the
//             chord, the light inside: outside the chord, on it: the open
//             half-space minus the chord (sphere.rs);
//   triangle: the far side of its plane inside the three planes through l
//             and its edges: four linear inequalities (polyhedron.rs),
//             visited through the BVH where a node's box (grown by a
//             margin) meets the visibility sheet (l, p(s), p(t1)): its
//             bounding box and its plane (mesh.rs's test on 4 of its axes;
//             conservative, so the union is the linear scan's).
// Bounded registers: the union is built in a sorted, disjoint list of at
// most SHK intervals (Spans). An interval that would make it SHK + 1 long
// drops the last one and ends the window there (e = its start): the list
// then holds the exact union on [s, e] (every interval meeting [s, e) was
// merged in; a dropped one starts at or after e). The caller integrates the
// lit pieces of [s, e] and runs the occluders again from s = e: exact for
// any number of intervals, at one more pass over the occluders per SHK - 1
// intervals (the cost grows only where the list overflows).
// Interval ends: f32, each to a few ulps of its geometry times its
// conditioning (a line grazing a shadow boundary at angle a: about
// u |p - l| / sin a, u = 2^-24); gaps and pieces no longer than
// SH_EPS (|o - l| + |t|) are closed / dropped (the CPU: 1e-10), which moves
// each end by at most that length.

const SHK: i32 = 8;
const SH_EPS: f32 = 1e-5;
const SH_INF: f32 = 3.0e38;

// The list's ends live in workgroup memory, one row per invocation of the
// 64-wide air-light pass (sh_id: its local index, set by segment_main), as
// the pass's list of lit lights does (segment_entry's seg_lit): no private
// array indexed at run time, which most shader compilers put in scratch
// memory. (On lavapipe the move from private arrays measured no change.)
// 2 x 8 x 64 f32 = 4 KiB of the 16 KiB WebGPU guarantees; the pass uses
// 6 KiB in all.
const SH_WG: u32 = 64u;
var<workgroup> sh_lo: array<array<f32, SHK>, SH_WG>;
var<workgroup> sh_hi: array<array<f32, SHK>, SH_WG>;
var<private> sh_id: u32;

struct Spans {
    n: i32,
    // the window [s, e] and |o - l|
    s: f32,
    e: f32,
    scale: f32,
}

fn sh_eps_at(scale: f32, t: f32) -> f32 {
    return SH_EPS * (scale + select(abs(t), 0.0, t >= SH_INF));
}

fn sh_eps(sp: ptr<function, Spans>, t: f32) -> f32 {
    return sh_eps_at((*sp).scale, t);
}

// merges [lo, hi] into the list (clipped to the window)
fn sh_insert(sp: ptr<function, Spans>, lo_in: f32, hi_in: f32) {
    var lo = max(lo_in, (*sp).s);
    var hi = min(hi_in, (*sp).e);
    if (!(lo <= hi)) {
        return;
    }
    let n = (*sp).n;
    var i0 = 0;
    while (i0 < n && sh_hi[sh_id][i0] + sh_eps(sp, sh_hi[sh_id][i0]) < lo) {
        i0 = i0 + 1;
    }
    var i1 = i0;
    while (i1 < n && sh_lo[sh_id][i1] <= hi + sh_eps(sp, hi)) {
        lo = min(lo, sh_lo[sh_id][i1]);
        hi = max(hi, sh_hi[sh_id][i1]);
        i1 = i1 + 1;
    }
    if (i1 > i0) {
        // replace entries i0 .. i1 - 1 by [lo, hi]
        sh_lo[sh_id][i0] = lo;
        sh_hi[sh_id][i0] = hi;
        let gone = i1 - i0 - 1;
        for (var k = i0 + 1; k + gone < n; k++) {
            sh_lo[sh_id][k] = sh_lo[sh_id][k + gone];
            sh_hi[sh_id][k] = sh_hi[sh_id][k + gone];
        }
        (*sp).n = n - gone;
        return;
    }
    var m = n;
    if (n == SHK) {
        if (i0 == SHK) {
            // after every entry: the window ends where it starts
            (*sp).e = lo;
            return;
        }
        // drop the last entry; the window ends at its start
        (*sp).e = sh_lo[sh_id][SHK - 1];
        m = SHK - 1;
    }
    for (var k = m; k > i0; k--) {
        sh_lo[sh_id][k] = sh_lo[sh_id][k - 1];
        sh_hi[sh_id][k] = sh_hi[sh_id][k - 1];
    }
    sh_lo[sh_id][i0] = lo;
    sh_hi[sh_id][i0] = min(hi, (*sp).e);
    (*sp).n = m + 1;
}

// [lo, hi] clipped to a + b t <= 0: (ok, lo, hi)
fn sh_clip(lo: f32, hi: f32, a: f32, b: f32) -> vec3f {
    var l = lo;
    var h = hi;
    if (b == 0.0) {
        if (a > 0.0) {
            return vec3f(0.0, l, h);
        }
    } else {
        let t = -a / b;
        if (b > 0.0) {
            h = min(h, t);
        } else {
            l = max(l, t);
        }
    }
    return vec3f(select(0.0, 1.0, l <= h), l, h);
}

fn sh_plane(sp: ptr<function, Spans>, l: vec3f, o: vec3f, d: vec3f, k: u32) {
    let b = params.offs.x + 2u * k;
    let p = scene_at(b).xyz;
    let n = scene_at(b + 1u).xyz;
    let s = dot(n, l - p);
    if (s == 0.0) {
        return;
    }
    let sg = select(-1.0, 1.0, s > 0.0);
    let c = sh_clip((*sp).s, (*sp).e, sg * dot(n, o - p), sg * dot(n, d));
    if (c.x > 0.0) {
        sh_insert(sp, c.y, c.z);
    }
}

// the chord of the ball (c, r) on o + t d: (count, t0, t1), intersect.wgsl's root formulas
fn sh_chord(o: vec3f, d: vec3f, c: vec3f, r: f32) -> vec3f {
    let oc = c - o;
    let b = dot(oc, d);
    let cc = dot(oc, oc) - r * r;
    let perp = oc - d * b;
    let disc = r * r - dot(perp, perp);
    if (disc < 0.0) {
        return vec3f(0.0);
    }
    let q = b + select(-sqrt(disc), sqrt(disc), b >= 0.0);
    var t0 = 0.0;
    var t1 = 0.0;
    if (q != 0.0) {
        t0 = cc / q;
        t1 = q;
    }
    return vec3f(1.0, min(t0, t1), max(t0, t1));
}

// the piece [lo, hi] of the window beyond the plane of tangency
// (pa + pb t <= 0): (ok, lo, hi)
fn sh_cone_iv(sp: ptr<function, Spans>, lo: f32, hi: f32, pa: f32, pb: f32) -> vec3f {
    return sh_clip(max(lo, (*sp).s), min(hi, (*sp).e), pa, pb);
}

// A ball's occluded set is at most three intervals: (light inside or on it)
// the window (or its part beyond the light's tangent plane) minus the chord,
// two pieces; (light outside) the chord and the tangent cone's one or two
// pieces beyond the plane of tangency. They are formed first and inserted at
// one call site of sh_insert (a loop of run-time length): on lavapipe, where
// a branch does not skip its code, each of the former fourteen inlined
// sh_insert calls ran for every ball.
fn sh_sphere(sp: ptr<function, Spans>, l: vec3f, o: vec3f, d: vec3f, k: u32) {
    let sph = scene_at(params.offs.y + 2u * k);
    let c = sph.xyz;
    let r = sph.w;
    let e = c - l;
    let dist = length(e);
    let f = (dist - r) * (dist + r);
    let ch = sh_chord(o, d, c, r);
    let w = o - l;
    var iv0 = vec3f(0.0);
    var iv1 = vec3f(0.0);
    var iv2 = vec3f(0.0);
    if (!(f > 0.0)) {
        // the light inside (f < 0: the whole window) or on the sphere (the
        // open half-space beyond the tangent plane), minus the chord
        var lo0 = (*sp).s;
        var hi0 = (*sp).e;
        var ok = true;
        if (f == 0.0) {
            let cl = sh_clip((*sp).s, (*sp).e, -dot(e, w), -dot(e, d));
            ok = cl.x > 0.0;
            lo0 = cl.y;
            hi0 = cl.z;
        }
        if (ok) {
            if (ch.x == 0.0) {
                iv0 = vec3f(1.0, lo0, hi0);
            } else {
                if (ch.y > lo0) {
                    iv0 = vec3f(1.0, lo0, min(ch.y, hi0));
                }
                if (ch.z < hi0) {
                    iv1 = vec3f(1.0, max(ch.z, lo0), hi0);
                }
            }
        }
    } else {
        if (ch.x > 0.0) {
            iv0 = vec3f(1.0, ch.y, ch.z);
        }
        let exd = cross(e, d);
        let exw = cross(e, w);
        let r2 = r * r;
        let qa = r2 * dot(d, d) - dot(exd, exd);
        let qb = r2 * dot(w, d) - dot(exw, exd);
        let qc = r2 * dot(w, w) - dot(exw, exw);
        let pa = f - dot(e, w);
        let pb = -dot(e, d);
        if (qa == 0.0) {
            if (qb == 0.0) {
                if (qc >= 0.0) {
                    iv1 = sh_cone_iv(sp, -SH_INF, SH_INF, pa, pb);
                }
            } else {
                let t = -qc / (2.0 * qb);
                iv1 = sh_cone_iv(sp, select(-SH_INF, t, qb > 0.0), select(t, SH_INF, qb > 0.0), pa, pb);
            }
        } else {
            let disc = qb * qb - qa * qc;
            if (disc < 0.0) {
                if (qa > 0.0) {
                    iv1 = sh_cone_iv(sp, -SH_INF, SH_INF, pa, pb);
                }
            } else {
                let q = -(qb + select(-sqrt(disc), sqrt(disc), qb >= 0.0));
                var r1 = 0.0;
                var r2b = 0.0;
                if (q != 0.0) {
                    r1 = q / qa;
                    r2b = qc / q;
                }
                let lo = min(r1, r2b);
                let hi = max(r1, r2b);
                if (qa < 0.0) {
                    iv1 = sh_cone_iv(sp, lo, hi, pa, pb);
                } else {
                    iv1 = sh_cone_iv(sp, -SH_INF, lo, pa, pb);
                    iv2 = sh_cone_iv(sp, hi, SH_INF, pa, pb);
                }
            }
        }
    }
    // (n_iv >= 2: the exit test at the end, segment_entry.wgsl's loop_note)
    let n_iv = select(2, 3, f > 0.0);
    var i = 0;
    loop {
        let iv = select(select(iv2, iv1, i == 1), iv0, i == 0);
        if (iv.x > 0.0) {
            sh_insert(sp, iv.y, iv.z);
        }
        i = i + 1;
        if (i >= n_iv) {
            break;
        }
    }
}

// triangle k of the triangle array at tb
fn sh_triangle(sp: ptr<function, Spans>, l: vec3f, o: vec3f, d: vec3f, tb: u32, k: u32) {
    let b = tb + 3u * k;
    let v0 = scene_at(b).xyz;
    let e1 = scene_at(b + 1u).xyz;
    let e2 = scene_at(b + 2u).xyz;
    let n = cross(e1, e2);
    let s = dot(n, l - v0);
    if (s == 0.0) {
        return;
    }
    let sg = select(-1.0, 1.0, s > 0.0);
    var c = sh_clip((*sp).s, (*sp).e, sg * dot(n, o - v0), sg * dot(n, d));
    if (c.x == 0.0) {
        return;
    }
    let w = o - l;
    let a0 = v0 - l;
    let a1 = v0 + e1 - l;
    let a2 = v0 + e2 - l;
    for (var i = 0; i < 3; i++) {
        var m = cross(a0, a1);
        if (i == 1) {
            m = cross(a1, a2);
        }
        if (i == 2) {
            m = cross(a2, a0);
        }
        c = sh_clip(c.y, c.z, sg * dot(m, w), sg * dot(m, d));
        if (c.x == 0.0) {
            return;
        }
    }
    sh_insert(sp, c.y, c.z);
}

// does node k (of the node array at nb0) meet the sheet, its box grown by
// mg: the sheet's bounding box [bmin, bmax] and its plane (normal sn,
// offset so = sn . l)?
fn sh_node_meets(nb0: u32, k: u32, bmin: vec3f, bmax: vec3f, sn: vec3f, so: f32, mg: f32) -> bool {
    let nb = nb0 + 2u * k;
    let lo = scene_at(nb).xyz - vec3f(mg);
    let hi = scene_at(nb + 1u).xyz + vec3f(mg);
    if (any(bmin > hi) || any(bmax < lo)) {
        return false;
    }
    let c = 0.5 * (lo + hi);
    let h = 0.5 * (hi - lo);
    let rr = dot(h, abs(sn));
    let x = dot(sn, c) - so;
    return abs(x) <= rr + mg * (abs(sn.x) + abs(sn.y) + abs(sn.z));
}

// the triangles of the BVH whose nodes are at nb0 (nn of them), triangles
// at tb0 and escape links at eb0 (the scene's, or a light's own selection)
fn sh_mesh(sp: ptr<function, Spans>, l: vec3f, o: vec3f, d: vec3f, nb0: u32, tb0: u32, nn: u32, eb0: u32) {
    if (nn == 0u) {
        return;
    }
    let p0 = o + d * (*sp).s;
    var p1: vec3f;
    var p2: vec3f;
    var quad = false;
    if ((*sp).e < SH_INF) {
        p1 = o + d * (*sp).e;
        p2 = p1;
    } else {
        // the wedge inside the root box: the quadrilateral l, p0, p0 + T d, l + T d
        let rb = nb0;
        let rmin = scene_at(rb).xyz;
        let rmax = scene_at(rb + 1u).xyz;
        var far = 0.0;
        for (var c = 0u; c < 8u; c++) {
            let x = select(rmin, rmax, vec3<bool>((c & 1u) != 0u, (c & 2u) != 0u, (c & 4u) != 0u));
            far = max(far, length(x - l));
        }
        let big = 1.01 * (far + length(p0 - l)) + 1.0;
        p1 = p0 + d * big;
        p2 = l + d * big;
        quad = true;
    }
    let bmin = min(min(l, p0), min(p1, p2));
    let bmax = max(max(l, p0), max(p1, p2));
    var sn = cross(p0 - l, p1 - l);
    if (quad) {
        sn = cross(p0 - l, d);
    }
    let size = max(max(max(abs(bmin.x), abs(bmin.y)), max(abs(bmin.z), abs(bmax.x))), max(abs(bmax.y), abs(bmax.z)));
    // margin: f32 rounding of the sheet and the boxes, with room (1e-5 relative)
    let mg = 1e-5 * (1.0 + size);
    let so = dot(sn, l);
    var snn = sn;
    var son = so;
    if (all(sn == vec3f(0.0))) {
        // a degenerate sheet (the segment points at the light): boxes only
        snn = vec3f(0.0);
        son = 0.0;
    }
    // stackless (intersect.wgsl's bvh_trace): depth-first by escape links,
    // the subtrees whose grown boxes miss the sheet skipped
    // (the loops test at the end of the body: segment_entry.wgsl's loop_note;
    // nn > 0 here)
    var node = 0u;
    loop {
        let nb = nb0 + 2u * node;
        let first = u32(scene_at(nb).w);
        let count = u32(scene_at(nb + 1u).w);
        let meets = sh_node_meets(nb0, node, bmin, bmax, snn, son, mg);
        if (meets && count > 0u) {
            var k = first;
            loop {
                sh_triangle(sp, l, o, d, tb0, k);
                k = k + 1u;
                if (k >= first + count) {
                    break;
                }
            }
        }
        node = select(bvh_escape(eb0, node), first, meets && count == 0u);
        if (node >= nn) {
            break;
        }
    }
}

// the occluded union on the window [s, e] of sp (e may shrink: see above)
// for light li, over its own occluders (airlight-core's LightShadow: the
// planes and spheres that may reach its cone, and a BVH of the triangles
// inside it): the record [cs + 2 li] = (plane list, planes, sphere list,
// spheres), [cs + 2 li + 1] = (nodes, triangles, node count, 0), buffer
// offsets, the lists one index per vec4 (x)
fn sh_collect(sp: ptr<function, Spans>, l: vec3f, o: vec3f, d: vec3f, li: u32) {
    let cb = params.offs3.x + 2u * li;
    let c0 = scene_at(cb);
    let c1 = scene_at(cb + 1u);
    // (the loops test at the end of the body, entered where there is work:
    // segment_entry.wgsl's loop_note)
    let pl = u32(c0.x);
    let np = u32(c0.y);
    if (np > 0u) {
        var i = 0u;
        loop {
            sh_plane(sp, l, o, d, u32(scene_at(pl + i).x));
            i = i + 1u;
            if (i >= np) {
                break;
            }
        }
    }
    let sl = u32(c0.z);
    let ns = u32(c0.w);
    if (ns > 0u) {
        var i = 0u;
        loop {
            sh_sphere(sp, l, o, d, u32(scene_at(sl + i).x));
            i = i + 1u;
            if (i >= ns) {
                break;
            }
        }
    }
    sh_mesh(sp, l, o, d, u32(c1.x), u32(c1.y), u32(c1.z), u32(c1.w));
}

// the next lit piece (ok, a, b; b < 0: unbounded) of the window [a, e] whose
// occluded intervals are the n entries of this invocation's list (shadow.wgsl),
// from entry *m on (*m == n: the piece up to the window's end e; last: e is
// the segment's end t1); gaps and pieces no longer than SH_EPS are skipped
fn next_piece(a: ptr<function, f32>, m: ptr<function, i32>, n: i32, e: f32, last: bool, unbounded: bool, scale: f32) -> vec3f {
    // (the exit test at the end of the body: segment_entry.wgsl's loop_note)
    if (*m > n) {
        return vec3f(0.0);
    }
    loop {
        let k = *m;
        *m = k + 1;
        let pa = *a;
        if (k < n) {
            let lo = sh_lo[sh_id][k];
            let hi = sh_hi[sh_id][k];
            if (hi - lo > sh_eps_at(scale, hi)) {
                *a = max(pa, hi);
                if (lo - pa > sh_eps_at(scale, lo)) {
                    return vec3f(1.0, pa, lo);
                }
            }
        } else if (last && unbounded) {
            return vec3f(1.0, pa, -1.0);
        } else if (e - pa > sh_eps_at(scale, e)) {
            return vec3f(1.0, pa, e);
        }
        if (*m > n) {
            break;
        }
    }
    return vec3f(0.0);
}
