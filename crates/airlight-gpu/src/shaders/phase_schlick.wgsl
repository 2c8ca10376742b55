// phase_schlick: (1 - k^2)/(4 pi (1 - k mu)^2), 1 - k mu = (1 - k) + k omm.
// On the v side poles at v = +-i sqrt((1 - k)/(1 + k)).
fn phase_series(omm: S, opm: S, p: vec4f) -> S {
    let k = p.x;
    let d = s_affine(omm, k, 1.0 - k);
    return s_scale(s_recip(s_mul(d, d)), (1.0 - k * k) * FRAC_1_4PI_F);
}
fn phase_value(omm: f32, opm: f32, p: vec4f) -> f32 {
    let k = p.x;
    let d = omm * k + (1.0 - k);
    return (1.0 - k * k) * FRAC_1_4PI_F / (d * d);
}
fn phase_sing(p: vec4f) -> vec2f {
    let s = sqrt((1.0 - p.x) / (1.0 + p.x));
    return vec2f(s, 1.0 / s);
}
