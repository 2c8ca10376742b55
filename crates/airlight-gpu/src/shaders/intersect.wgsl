// intersect: ray-scene intersection in f32 over one packed scene buffer
// (airlight-core's scene model: planes, spheres, the triangles' BVH), the
// same tests as scene/shapes.rs and scene/bvh.rs:
// - plane: t = (p - o).n / (d.n);
// - sphere: discriminant from the perpendicular distance, roots q and c/q;
// - triangle: Moeller-Trumbore; BVH: a stackless depth-first walk by escape
//   links (render.rs's escapes), no depth limit.
// Layout of `scene` (vec4f each; integers stored as exact f32 values, so no
// bit patterns travel through float registers):
//   plane k:    [pl + 2k] = (point, object),  [pl + 2k + 1] = (unit normal, 0)
//   sphere k:   [sp + 2k] = (center, radius), [sp + 2k + 1] = (object, 0, 0, 0)
//   node k:     [nd + 2k] = (min, left_first), [nd + 2k + 1] = (max, count);
//               its escape link: [es + k / 4][k % 4] (es = offs3.w)
//   triangle k: [tr + 3k] = (v0, object), [tr + 3k + 1] = (e1, 0), [tr + 3k + 2] = (e2, 0)
//   light k:    [li + 3k] = (position, kind), [li + 3k + 1] = (axis, p0),
//               [li + 3k + 2] = (intensity rgb, p1)
//   albedo k:   [al + k];  sample offset s: [so + s] = (sx, sy, 0, 0)
//   tables:     [tb + i], the tabulated profiles' records (table.wgsl),
//               a light's p0 its base relative to tb
//   occluders:  [cs + 2k], [cs + 2k + 1]: light k's record (shadow.wgsl
//               sh_collect), then the lists and per-light BVHs it points at

struct Params {
    cam_pos: vec4f,    // position, tan(fov_y / 2)
    cam_fwd: vec4f,    // forward, 0
    cam_right: vec4f,  // right, 0
    cam_up: vec4f,     // up', 0
    sigma_t: vec4f,    // rgb, shadow-ray offset scale
    background: vec4f, // rgb, 0
    counts: vec4u,     // planes, spheres, nodes, triangles
    counts2: vec4u,    // lights, samples per pixel, width, height
    offs: vec4u,       // offsets of planes, spheres, nodes, triangles
    offs2: vec4u,      // offsets of lights, albedos, sample offsets, tables
    offs3: vec4u,      // offset of the lights' occluder records (shadow.wgsl), band's first row, band's rows, the BVH's escape links
}

@group(0) @binding(2) var<uniform> params: Params;

// The scene buffer (render.rs's pack) and its vec4 i. A storage buffer here;
// where the scene fits, the renderer binds it as up to four uniform pages
// instead (shader::frame_source swaps this declaration and function for the
// generated ones of shader::uniform_scene): on lavapipe a storage load
// gathers lane by lane through a stack slot (docs/gpu.md, fifth round)
@group(0) @binding(0) var<storage, read> scene: array<vec4f>;
fn scene_at(i: u32) -> vec4f {
    return scene[i];
}

// the tabulated profiles' records (table.wgsl) of the frame path
fn table_data(i: u32) -> vec4f {
    return scene_at(params.offs2.w + i);
}

const T_INF: f32 = 3.0e38;
const NO_HIT: f32 = -1.0;

struct Hit {
    t: f32,       // NO_HIT when nothing is hit
    n: vec3f,     // unit geometric normal (not turned towards the ray)
    object: u32,
}

struct RayInv {
    inv: vec3f,
    par: vec3<bool>, // d parallel to the slab (component exactly 0)
}

fn ray_inv(d: vec3f) -> RayInv {
    var r: RayInv;
    r.par = d == vec3f(0.0);
    r.inv = 1.0 / select(d, vec3f(1.0), r.par);
    return r;
}

fn hit_plane(o: vec3f, d: vec3f, k: u32, t_min: f32, t_max: f32) -> f32 {
    let b = params.offs.x + 2u * k;
    let p = scene_at(b).xyz;
    let n = scene_at(b + 1u).xyz;
    let dn = dot(d, n);
    if (dn == 0.0) {
        return NO_HIT;
    }
    let t = dot(p - o, n) / dn;
    if (t > t_min && t < t_max) {
        return t;
    }
    return NO_HIT;
}

fn hit_sphere(o: vec3f, d: vec3f, k: u32, t_min: f32, t_max: f32) -> f32 {
    let s = scene_at(params.offs.y + 2u * k);
    let oc = s.xyz - o;
    let r = s.w;
    let b = dot(oc, d);
    let c = dot(oc, oc) - r * r;
    let perp = oc - d * b;
    let disc = r * r - dot(perp, perp);
    if (disc < 0.0) {
        return NO_HIT;
    }
    let q = b + select(-sqrt(disc), sqrt(disc), b >= 0.0);
    var t0 = 0.0;
    var t1 = 0.0;
    if (q != 0.0) {
        t0 = c / q;
        t1 = q;
    }
    let lo = min(t0, t1);
    let hi = max(t0, t1);
    if (lo > t_min && lo < t_max) {
        return lo;
    }
    if (hi > t_min && hi < t_max) {
        return hi;
    }
    return NO_HIT;
}

fn hit_triangle(o: vec3f, d: vec3f, k: u32, t_min: f32, t_max: f32) -> f32 {
    let b = params.offs.w + 3u * k;
    let v0 = scene_at(b).xyz;
    let e1 = scene_at(b + 1u).xyz;
    let e2 = scene_at(b + 2u).xyz;
    let p = cross(d, e2);
    let det = dot(e1, p);
    if (det == 0.0) {
        return NO_HIT;
    }
    let inv = 1.0 / det;
    let s = o - v0;
    let u = dot(s, p) * inv;
    if (u < 0.0 || u > 1.0) {
        return NO_HIT;
    }
    let q = cross(s, e1);
    let v = dot(d, q) * inv;
    if (v < 0.0 || u + v > 1.0) {
        return NO_HIT;
    }
    let t = dot(e2, q) * inv;
    if (t > t_min && t < t_max) {
        return t;
    }
    return NO_HIT;
}

// entry distance into node k's box if the ray enters it before t_max. The
// three slabs at once, without branches (on lavapipe both sides of a branch
// run): a slab the ray is parallel to bounds nothing, or misses when o lies
// outside it (the same answers as the test per axis with a branch)
fn hit_node(o: vec3f, ri: RayInv, k: u32, t_min: f32, t_max: f32) -> f32 {
    let b = params.offs.z + 2u * k;
    let mn = scene_at(b).xyz;
    let mx = scene_at(b + 1u).xyz;
    let t0 = (mn - o) * ri.inv;
    let t1 = (mx - o) * ri.inv;
    let tl = select(min(t0, t1), vec3f(-T_INF), ri.par);
    let th = select(max(t0, t1), vec3f(T_INF), ri.par);
    let outside = ri.par & ((o < mn) | (o > mx));
    let lo = max(t_min, max(tl.x, max(tl.y, tl.z)));
    let hi = min(t_max, min(th.x, min(th.y, th.z)));
    return select(NO_HIT, lo, lo <= hi && !any(outside));
}

struct TriHit {
    t: f32,
    k: u32,
}

// node k's escape link of the escape array at eb (render.rs's escapes: the
// node a depth-first walk visits next when it skips k's subtree; the node
// count past the last), four to a vec4
fn bvh_escape(eb: u32, k: u32) -> u32 {
    return u32(scene_at(eb + (k >> 2u))[k & 3u]);
}

// nearest triangle hit in (t_min, t_max), or the first one when `any`.
// Stackless: a depth-first walk (left child first) by escape links, each
// node visited at most once, its box tested against (t_min, t_max) with
// t_max the nearest hit so far. No stack: a private array indexed at run
// time costs lavapipe by its size (BVH_STACK 50 against 12 was 20 ms of a
// 148 ms render pass at 960x540), and it capped the depth.
fn bvh_trace(o: vec3f, d: vec3f, t_min: f32, t_max_in: f32, any: bool) -> TriHit {
    var best: TriHit;
    best.t = NO_HIT;
    best.k = 0u;
    let nn = params.counts.z;
    let eb = params.offs3.w;
    let ri = ray_inv(d);
    var t_max = t_max_in;
    // the loops test at the end of the body, entered where there is work
    // (segment_entry.wgsl's loop_note: on lavapipe a test at the top ran one
    // more masked body)
    if (nn == 0u) {
        return best;
    }
    var node = 0u;
    loop {
        let nb = params.offs.z + 2u * node;
        let first = u32(scene_at(nb).w);
        let count = u32(scene_at(nb + 1u).w);
        let enter = hit_node(o, ri, node, t_min, t_max) >= 0.0;
        if (enter && count > 0u) {
            var k = first;
            loop {
                let t = hit_triangle(o, d, k, t_min, t_max);
                if (t >= 0.0) {
                    t_max = t;
                    best.t = t;
                    best.k = k;
                    if (any) {
                        return best;
                    }
                }
                k = k + 1u;
                if (k >= first + count) {
                    break;
                }
            }
        }
        node = select(bvh_escape(eb, node), first, enter && count == 0u);
        if (node >= nn) {
            break;
        }
    }
    return best;
}

// the nearest surface hit in (t_min, t_max)
fn scene_hit(o: vec3f, d: vec3f, t_min: f32, t_max_in: f32) -> Hit {
    var h: Hit;
    h.t = NO_HIT;
    h.n = vec3f(0.0, 1.0, 0.0);
    h.object = 0u;
    var t_max = t_max_in;
    // (the loops test at the end of the body: segment_entry.wgsl's loop_note)
    if (params.counts.x > 0u) {
        var k = 0u;
        loop {
            let t = hit_plane(o, d, k, t_min, t_max);
            if (t >= 0.0) {
                t_max = t;
                let b = params.offs.x + 2u * k;
                h.t = t;
                h.n = scene_at(b + 1u).xyz;
                h.object = u32(scene_at(b).w);
            }
            k = k + 1u;
            if (k >= params.counts.x) {
                break;
            }
        }
    }
    if (params.counts.y > 0u) {
        var k = 0u;
        loop {
            let t = hit_sphere(o, d, k, t_min, t_max);
            if (t >= 0.0) {
                t_max = t;
                let s = scene_at(params.offs.y + 2u * k);
                h.t = t;
                h.n = (o + d * t - s.xyz) / s.w;
                h.object = u32(scene_at(params.offs.y + 2u * k + 1u).x);
            }
            k = k + 1u;
            if (k >= params.counts.y) {
                break;
            }
        }
    }
    let th = bvh_trace(o, d, t_min, t_max, false);
    if (th.t >= 0.0) {
        let b = params.offs.w + 3u * th.k;
        h.t = th.t;
        h.n = normalize(cross(scene_at(b + 1u).xyz, scene_at(b + 2u).xyz));
        h.object = u32(scene_at(b).w);
    }
    return h;
}

// true when a surface blocks (t_min, t_max)
fn scene_occluded(o: vec3f, d: vec3f, t_min: f32, t_max: f32) -> bool {
    if (params.counts.x > 0u) {
        var k = 0u;
        loop {
            if (hit_plane(o, d, k, t_min, t_max) >= 0.0) {
                return true;
            }
            k = k + 1u;
            if (k >= params.counts.x) {
                break;
            }
        }
    }
    if (params.counts.y > 0u) {
        var k = 0u;
        loop {
            if (hit_sphere(o, d, k, t_min, t_max) >= 0.0) {
                return true;
            }
            k = k + 1u;
            if (k >= params.counts.y) {
                break;
            }
        }
    }
    return bvh_trace(o, d, t_min, t_max, true).t >= 0.0;
}
