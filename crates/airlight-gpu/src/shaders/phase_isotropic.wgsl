// phase_isotropic: phase(mu) = 1/(4 pi). No singularity.
fn phase_series(omm: S, opm: S, p: vec4f) -> S {
    return s_const(FRAC_1_4PI_F);
}
fn phase_value(omm: f32, opm: f32, p: vec4f) -> f32 {
    return FRAC_1_4PI_F;
}
// distance of the phase's singularities from the real v axis (they lie at +-i s)
fn phase_sing_v(p: vec4f) -> f32 {
    return 1.0;
}
