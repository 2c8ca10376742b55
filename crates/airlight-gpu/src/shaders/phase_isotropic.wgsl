// phase_isotropic: phase(mu) = 1/(4 pi). No singularity.
fn phase_series(omm: S, opm: S, p: vec4f) -> S {
    return s_const(FRAC_1_4PI_F);
}
fn phase_value(omm: f32, opm: f32, p: vec4f) -> f32 {
    return FRAC_1_4PI_F;
}
// the phase's singularities lie at v = +-i s (nu = +-i/s): (min s, min 1/s);
// none here, and +-i (where mu(v) is singular) is accounted for by the planner
fn phase_sing(p: vec4f) -> vec2f {
    return vec2f(1.0, 1.0);
}
