// phase_rayleigh: 3/(16 pi) (1 + mu^2), with 1 + mu^2 = (omm^2 + opm^2)/2.
// A polynomial in mu: singular only where mu(v) is (v = +-i).
fn phase_series(omm: S, opm: S, p: vec4f) -> S {
    return s_scale(s_add(s_mul(omm, omm), s_mul(opm, opm)), 3.0 / (32.0 * PI_F));
}
fn phase_value(omm: f32, opm: f32, p: vec4f) -> f32 {
    return (omm * omm + opm * opm) * (3.0 / (32.0 * PI_F));
}
fn phase_sing(p: vec4f) -> vec2f {
    return vec2f(1.0, 1.0);
}
