// job: one air-light evaluation (one ray segment, one light, one medium
// channel) in the dual variables of airlight-core's `frame.rs`, v in (0, inf)
// along the whole line (v < 1 before the foot of the perpendicular, nu = 1/v
// after it):
//   geo0 = (v_lo, v_hi (< 0: unbounded), H = sigma_t h, E_lo)
//   geo1 = (ln_pre, d_el, d_c, light kind: 0 point, 1 cos_power, 2 cone)
//   geo2 = (x_ref, y_lo = v_lo - x_ref, y_hi = v_hi - x_ref, A = 1 - d_el)
//   geo3 = (K, dv = v_hi - v_lo (< 0: unbounded), x_c - x_ref, 0)
//   phase = phase parameters, prof = profile parameters
// with E_lo = -sigma_t |p(t_min) - l| the kernel's exponent at v_lo (the
// largest on the segment) and ln_pre = ln(2 sigma_s I / h). The air-light is
//   e^{ln_pre} Int_{v_lo}^{v_hi} e^{E_lo - H (v - v_lo)} f(v) / (1 + v^2) dv.
// The geo2/geo3 numbers are differences the host forms in f64, so that f32
// keeps their digits: on the v side
//   1 - cos_l = (A (v - x_c)^2 + K) / (1 + v^2),  x_c = d_c / A,  K = d_out^2 / A
// (a sum of two non-negative terms: no cancellation however narrow the cone),
// and the planner works in y = v - x_ref (x_ref = x_c where the crossing of
// the cone's axis plane lies near the segment, else 0), so that v - x_c is an
// f32 number of its own, not the difference of two rounded ones. dv is the
// segment's length in v (a short segment far from the light has
// dv << v_lo). A = 0 (ray parallel to the axis) has x_c = x_ref = 0 and K
// standing for 1 + d_el: 1 - cos_l = (0 v^2 - 2 d_c v + K)/(1 + v^2).
struct Job {
    geo0: vec4f,
    geo1: vec4f,
    geo2: vec4f,
    geo3: vec4f,
    phase: vec4f,
    prof: vec4f,
}

// The channel-dependent numbers of a job, per RGB channel of the medium:
// H = sigma_t h, E_lo = -sigma_t |p(t_min) - l|, ln_pre = ln(2 sigma_s I / h)
// (a channel that does not scatter: a large negative ln_pre, whose exp is 0).
// The geometry (v, the profile and phase arguments) is the same for the
// three, so airlight_rgb evaluates f = profile x phase once per node and
// applies the three kernels; the planner grades the pieces for the largest
// H (geo0.z), which keeps H r <= 1 for every channel.
struct Chan {
    h: vec3f,
    e_lo: vec3f,
    ln_pre: vec3f,
}

// the job's own channel, repeated (one-channel callers: eval, tests)
fn chan_of(j: Job) -> Chan {
    return Chan(vec3f(j.geo0.z), vec3f(j.geo0.w), vec3f(j.geo1.x));
}

// 1 where the three channels agree (a grey medium: one evaluation serves
// all), else 3
fn chan_count(ch: Chan) -> i32 {
    let same = all(ch.h == vec3f(ch.h.x)) && all(ch.e_lo == vec3f(ch.e_lo.x)) && all(ch.ln_pre == vec3f(ch.ln_pre.x));
    return select(3, 1, same);
}
