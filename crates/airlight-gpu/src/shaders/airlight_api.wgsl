// airlight_api: the public per-ray entry of the library, for a user's own
// shader (airlight_gpu::api::library composes it with what it calls; no
// bindings, no entry points). Stable: these two structs and this function.
//
//   fn airlight_segment(dir: vec3f, t_min: f32, t_max: f32,
//                       light: AirlightLight, medium: AirlightMedium) -> vec3f
//
// The single-scattered radiance (W sr^-1 m^-2, RGB) that reaches the ray's
// origin o from the segment [t_min, t_max] of o + t dir (dir any non-zero
// length; t in units of |dir| = 1, i.e. t is a distance along the unit
// direction; t_max < 0: unbounded), lit by one light in a homogeneous medium:
//   L = Int_{t_min}^{t_max} sigma_s e^{-sigma_t t} I(w_l) p(cos) e^{-sigma_t |p - l|} / |p - l|^2 dt
// per channel (conventions.md sections 1-3): e^{-sigma_t t_min} times the
// contract's L_m of the segment, which arrives at p(t_min); the same for
// t_min = 0. With no visibility term (the
// caller splits the segment where it is shadowed: the sum over lit intervals
// is the shadowed air-light). The light's position enters relative to the
// ray's origin, `light.to_light.xyz = l - o`, which the caller should form in
// f64 on the host (per frame, relative to the camera) or as the difference
// of two f32 positions: the frame is then exact for the f32 inputs and its
// error is bounded as in frame.wgsl, relative error of order
// eps |l - o| / h (h: the distance from the light to the ray's line). A
// caller that can form q x dir without that cancellation (the renderer's
// camera rays, from pixel offsets) passes it to airlight_segment_cx.
// A ray whose line passes through the light (h rounds to 0) gets 0 from that
// light (the integral diverges there), as the renderer does. The light's cone
// is culled first (segment_may_be_lit): a light whose cone the segment misses
// costs only that test.
struct AirlightLight {
    // xyz: l - o (the light relative to the ray's origin); w: profile kind
    // (0 uniform, 1 cos^e, 2 cone; 3 table, in the crate's renderer only,
    // whose scene buffer holds the records) as a float
    to_light: vec4f,
    // xyz: the spot's unit axis (any unit vector for a uniform light); w:
    // ignored here (the renderer's volumetric-shadow flag)
    axis: vec4f,
    // the profile's constants (airlight_gpu::shader::profile_params)
    profile: vec4f,
    // xyz: RGB radiant intensity on the axis, W/sr
    intensity: vec4f,
}

struct AirlightMedium {
    // xyz: RGB scattering coefficient sigma_s, 1/m
    sigma_s: vec4f,
    // xyz: RGB extinction coefficient sigma_t >= sigma_s, 1/m
    sigma_t: vec4f,
    // the phase function's parameters (airlight_gpu::shader::PhaseKind::of);
    // the family is fixed when the library is composed
    phase: vec4f,
}

// Does the segment [0, t1] (t1 < 0: unbounded) of o + t d meet the lit cone
// of the light at o + q? airlight-core's scene::cone::segment_may_be_lit in
// f32: f(t) = (p - l).a - c |p - l| (c = cos_outer for the cone, 0 for cos^e)
// is concave; its maximum is at the clamped stationary point
// t* = x_h + h k / sqrt(1 - k^2), k = (d.a)/c, or at an end. Dark (false)
// only when that maximum is below -1e-5 (1 + |q| + t): a margin a hundred
// times f32's rounding, so the test errs towards "lit" (which costs time, not
// accuracy: airlight() skips dark pieces exactly).
fn segment_may_be_lit(q: vec3f, d: vec3f, t1: f32, axis: vec3f, kind: u32, prof: vec4f) -> bool {
    return segment_may_be_lit_m(q, d, t1, axis, kind, prof, 0.0);
}

// the same, the margin grown by 1e-5 extra (a q formed as a difference of
// numbers of size extra: airlight_segment's piece [t_min, t_max])
fn segment_may_be_lit_m(q: vec3f, d: vec3f, t1: f32, axis: vec3f, kind: u32, prof: vec4f, extra: f32) -> bool {
    if (kind == 0u) {
        return true;
    }
    var c = 0.0;
    if (kind == 2u) {
        c = max(1.0 - prof.y, 0.0);
    }
    if (kind == 3u) {
        // a table: dark for cos_l <= prof.z (Table::cos_dark_below); lit
        // beyond 90 degrees, the test's concavity fails: never culled
        if (prof.z < 0.0) {
            return true;
        }
        c = prof.z;
    }
    let x_h = dot(q, d);
    let h = length(q - d * x_h);
    let b = dot(d, axis);
    let a0 = -dot(q, axis);
    let unbounded = t1 < 0.0;
    if (unbounded && b >= c) {
        return true;
    }
    var ts = 0.0;
    if (c > 0.0 && abs(b) < c) {
        let k = b / c;
        ts = x_h + h * k / sqrt(1.0 - k * k);
    } else if (b >= c) {
        ts = t1;
    }
    let t = clamp(ts, 0.0, select(t1, 3.0e38, unbounded));
    let dt = t - x_h;
    let f = a0 + t * b - c * sqrt(dt * dt + h * h);
    return f > -1e-5 * (1.0 + length(q) + abs(t) + extra);
}

fn airlight_segment(dir: vec3f, t_min: f32, t_max: f32, light: AirlightLight, medium: AirlightMedium) -> vec3f {
    return airlight_segment_cx(dir, t_min, t_max, light, medium, frame_cx(light.to_light.xyz, dir));
}

// airlight_segment with the ray-light cross product and foot given, cx =
// (q x dir / |dir|, q . dir / |dir|) (frame.wgsl's frame_cx; the renderer's
// camera rays form it from pixel offsets, docs/gpu.md)
fn airlight_segment_cx(dir: vec3f, t_min: f32, t_max: f32, light: AirlightLight, medium: AirlightMedium, cx: vec4f) -> vec3f {
    let sj = airlight_segment_job(dir, t_min, t_max, light, medium, cx);
    if (!sj.ok) {
        return vec3f(0.0);
    }
    return airlight_rgb(sj.j, sj.ch) * sj.att * light.intensity.xyz;
}

// the job of airlight_segment_cx: the cone cull and the frame (ok: false
// when the piece is dark or has no frame), the channels, and the
// attenuation e^{-sigma_t t_min} from the origin to the piece's start (the
// job's exponent starts there)
struct AirlightSegmentJob {
    ok: bool,
    j: Job,
    ch: Chan,
    att: vec3f,
}

fn airlight_segment_job(dir: vec3f, t_min: f32, t_max: f32, light: AirlightLight, medium: AirlightMedium, cx: vec4f) -> AirlightSegmentJob {
    var sj: AirlightSegmentJob;
    sj.ok = false;
    let inten = light.intensity.xyz;
    let kind = u32(light.to_light.w);
    let dn = normalize(dir);
    // the piece itself [t_min, t_max] against the cone (a lit piece of a
    // shadowed segment may lie outside it): from p(t_min), q - t_min d
    let t1 = select(t_max - t_min, -1.0, t_max < 0.0);
    if (all(inten == vec3f(0.0))
        || !segment_may_be_lit_m(light.to_light.xyz - dn * t_min, dn, t1, light.axis.xyz, kind, light.profile, t_min)) {
        return sj;
    }
    var fi: FrameIn;
    fi.q = vec4f(light.to_light.xyz, t_min);
    // the direction as given: frame_job forms the cross product with it and
    // divides by its length (a rounded unit vector would be another ray)
    fi.d = vec4f(dir, t_max);
    fi.axis = vec4f(light.axis.xyz, light.to_light.w);
    fi.prof = light.profile;
    fi.phase = medium.phase;
    let s = medium.sigma_s.xyz;
    let t = medium.sigma_t.xyz;
    // one frame and one evaluation for the three channels (the geometry is
    // theirs in common; the job's own H is the largest, for the planner)
    fi.medium = vec4f(max(max(s.x, s.y), s.z), max(max(t.x, t.y), t.z), 0.0, 0.0);
    let fo = frame_res_cx(fi, cx);
    if (!(fo.j.geo0.x > 0.0)) {
        return sj;
    }
    sj.ok = true;
    sj.j = fo.j;
    sj.ch = frame_chan(fo, s, t);
    sj.att = select(vec3f(1.0), exp(-t * t_min), t_min > 0.0);
    return sj;
}
