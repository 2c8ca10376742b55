// phase_cornette_shanks: 3 (1 - g^2)(1 + mu^2) / (8 pi (2 + g^2)(1 + g^2 - 2 g mu)^{3/2}),
// the base written as in HG; singular where HG is.
fn phase_series(omm: S, opm: S, p: vec4f) -> S {
    let g = p.x;
    let base = s_affine(omm, 2.0 * g, (1.0 - g) * (1.0 - g));
    let m2 = s_scale(s_add(s_mul(omm, omm), s_mul(opm, opm)), 0.5);
    return s_scale(s_mul(m2, s_pow(base, -1.5)), 3.0 * (1.0 - g * g) / (8.0 * PI_F * (2.0 + g * g)));
}
fn phase_value(omm: f32, opm: f32, p: vec4f) -> f32 {
    let g = p.x;
    let base = omm * (2.0 * g) + (1.0 - g) * (1.0 - g);
    let m2 = (omm * omm + opm * opm) * 0.5;
    return m2 / (base * sqrt(base)) * (3.0 * (1.0 - g * g) / (8.0 * PI_F * (2.0 + g * g)));
}
fn phase_sing(p: vec4f) -> vec2f {
    let s = hg_sing_v(p.x);
    return vec2f(s, 1.0 / s);
}
