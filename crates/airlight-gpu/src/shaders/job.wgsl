// job: one air-light evaluation (one ray segment, one light, one medium
// channel) in the dual variables of airlight-core's `frame.rs`, v in (0, inf)
// along the whole line (v < 1 before the foot of the perpendicular, nu = 1/v
// after it):
//   geo0 = (v_lo, v_hi (< 0: unbounded), H = sigma_t h, E_lo)
//   geo1 = (ln_pre, d_el, d_c, light kind: 0 point, 1 cos_power, 2 cone)
//   phase = phase parameters, prof = profile parameters
// with E_lo = -sigma_t |p(t_min) - l| the kernel's exponent at v_lo (the
// largest on the segment) and ln_pre = ln(2 sigma_s I / h). The air-light is
//   e^{ln_pre} Int_{v_lo}^{v_hi} e^{E_lo - H (v - v_lo)} f(v) / (1 + v^2) dv.
struct Job {
    geo0: vec4f,
    geo1: vec4f,
    phase: vec4f,
    prof: vec4f,
}
