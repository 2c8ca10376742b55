// frame: the ray-light frame of airlight-core's frame.rs, in f32 on the
// device, relative to the light: from q = l - o, the ray's direction d, its
// segment [t_min, t_max], the light's axis a and the medium it builds the
// Job that eval.rs's job_of builds on the host in f64 (job.wgsl):
//   c = q x d_raw / |d_raw|, h = |c|, x_h = q . d_raw / |d_raw| (the foot),
//   dt = t - x_h, r = sqrt(h^2 + dt^2), v = (r + dt)/h (dt >= 0) or h/(r - dt) (dt < 0),
//   dv = (t_max - t_min)(v_lo + v_hi)/(r_lo + r_hi)   (no difference of v's),
//   e2 = -(d x c)/h (from the light towards the foot), e3 = d x e2,
//   d_el = d . a, d_c = e2 . a, d_out = e3 . a,
//   A = 1 - d_el = (d_c^2 + d_out^2)/(1 + d_el) where d_el > 0 (1 - mu / 1 + mu forms),
//   x_c = d_c / A, K = d_out^2 / A.
// Error, taking the f32 inputs q, d as the exact ray and light (eps = 2^-24;
// d is used as given, not normalised first: the rounded unit vector is
// another ray, eps |q| away at the light): each component of c is a
// difference of two products of size <= |q|, so |c| has absolute error
// <= 2 eps |q| and h relative error <= 2 eps + 4 eps |l - o| / h. (Kahan's
// fma-compensated a b - c d was tried: on lavapipe the compensation terms
// fma(-c, d, c d) are folded to 0 by the shader compiler, an algebraic
// identity it may apply, so it bought nothing and was removed.) x_h has
// absolute error <= 3 eps |q|, hence dt too (plus eps |t|), and v (log-
// derivative 1/r in dt, -1/h in h) relative error
// <= rel(h) + 4 eps + eps (3 |q| + |t|) / r(t).
// The air-light is ~ 1/h near a light, so its relative error is of order
// eps |l - o| / h: below 1e-3 for h / |l - o| >= 2.4e-4. What f32 cannot
// give here is h for a ray aimed at the light: the rounding of q itself is
// an eps |q| move of the light. The fallback: where c rounds to 0 exactly
// there is no frame; frame_job marks the job (v_lo = -1) and the caller takes
// the on-line limit (airlight-core's Geometry::OnLine). Camera rays do
// better: the renderer forms c and x_h from the sample's offset to the
// light's projected position (segment_entry.wgsl's camera_cx, relative error
// O(eps) for every h > 0) and passes them to frame_res_cx (docs/gpu.md).

struct FrameIn {
    // xyz: l - o, w: t_min
    q: vec4f,
    // xyz: direction (any length), w: t_max (< 0: unbounded)
    d: vec4f,
    // xyz: the light's axis (unit), w: light kind
    axis: vec4f,
    // sigma_s, sigma_t, -, -
    medium: vec4f,
    prof: vec4f,
    phase: vec4f,
}

// v at dt = t - x_h, cancellation-free on both sides of the foot
fn frame_v(h: f32, dt: f32, r: f32) -> f32 {
    if (dt >= 0.0) {
        return (r + dt) / h;
    }
    return h / (r - dt);
}

// the job, with h and r_lo = |p(t_min) - l| for the per-channel numbers
// (frame_chan)
struct FrameRes {
    j: Job,
    h: f32,
    r_lo: f32,
}

fn frame_job(fi: FrameIn) -> Job {
    return frame_res(fi).j;
}

// H, E_lo and ln_pre of the RGB channels (sigma_s s, sigma_t t) on the
// frame of fo (whose job was built for the largest sigma_t: the planner's H).
// A channel that does not scatter gets ln_pre = -1e4 (its exp is 0; no
// infinities in a shader).
fn frame_chan(fo: FrameRes, s: vec3f, t: vec3f) -> Chan {
    let lp = log(2.0 * max(s, vec3f(1e-37)) / fo.h);
    return Chan(t * fo.h, -t * fo.r_lo, select(lp, vec3f(-1e4), s <= vec3f(0.0)));
}

// the cross product c = q x d / |d| (xyz) and the foot x_h = q . d / |d| (w)
// of the ray's direction as given
fn frame_cx(q: vec3f, d: vec3f) -> vec4f {
    let dn = length(d);
    return vec4f(cross(q, d) / dn, dot(q, d) / dn);
}

fn frame_res(fi: FrameIn) -> FrameRes {
    return frame_res_cx(fi, frame_cx(fi.q.xyz, fi.d.xyz));
}

// the frame from a cross product and foot cx (frame_cx's layout) formed by
// the caller: a renderer's camera rays form them from the sample's offset to
// the light's image (segment_entry.wgsl's camera_cx), exact where q x d
// cancels; everything else as frame_res
fn frame_res_cx(fi: FrameIn, cx: vec4f) -> FrameRes {
    var j: Job;
    let d = fi.d.xyz / length(fi.d.xyz);
    let t_min = fi.q.w;
    let t_max = fi.d.w;
    let unbounded = t_max < 0.0;
    let c = cx.xyz;
    let h = length(c);
    if (!(h > 0.0)) {
        j.geo0 = vec4f(-1.0, 0.0, 0.0, 0.0);
        return FrameRes(j, 0.0, 0.0);
    }
    let x_h = cx.w;
    let sigma_s = fi.medium.x;
    let sigma_t = fi.medium.y;
    let dt_lo = t_min - x_h;
    let r_lo = sqrt(h * h + dt_lo * dt_lo);
    let v_lo = max(frame_v(h, dt_lo, r_lo), 1e-30);
    var v_hi = -1.0;
    var dv = -1.0;
    if (!unbounded) {
        let dt_hi = t_max - x_h;
        let r_hi = sqrt(h * h + dt_hi * dt_hi);
        v_hi = frame_v(h, dt_hi, r_hi);
        dv = (t_max - t_min) * (v_lo + v_hi) / (r_lo + r_hi);
        if (v_hi > 1e30) {
            v_hi = -1.0;
            dv = -1.0;
        }
    }
    let kind = fi.axis.w;
    let a_ax = fi.axis.xyz;
    let e2 = -cross(d, c) / h;
    let e3 = cross(d, e2);
    let d_el = dot(d, a_ax);
    let d_c = dot(e2, a_ax);
    let d_out = dot(e3, a_ax);
    var big_a = 1.0 - d_el;
    if (d_el > 0.0) {
        big_a = (d_c * d_c + d_out * d_out) / (1.0 + d_el);
    }
    var x_c = 0.0;
    var k = 1.0 + d_el;
    var w = d_c;
    if (big_a > 1e-20) {
        x_c = d_c / big_a;
        k = d_out * d_out / big_a;
        w = 0.0;
    }
    // the cone and a table (kinks in 1 - cos_l) plan relative to the crossing
    let cone = u32(kind) == 2u || u32(kind) == 3u;
    let near = cone && big_a > 1e-20 && x_c >= 0.5 * v_lo && (v_hi < 0.0 || x_c <= 2.0 * v_hi) && x_c <= 1e4;
    let x_ref = select(0.0, x_c, near);
    let y_hi = select(v_hi - x_ref, 3.0e38, v_hi < 0.0);
    j.geo0 = vec4f(v_lo, v_hi, sigma_t * h, -sigma_t * r_lo);
    j.geo1 = vec4f(log(2.0 * sigma_s / h), d_el, d_c, kind);
    j.geo2 = vec4f(x_ref, v_lo - x_ref, y_hi, big_a);
    j.geo3 = vec4f(k, dv, x_c - x_ref, w);
    j.phase = fi.phase;
    j.prof = fi.prof;
    return FrameRes(j, h, r_lo);
}
