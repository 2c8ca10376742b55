// profile_cos_power: max(cos_l, 0)^e, p.x = e. Kink at cos_l = 0. The smooth
// branch c^e has poles of order e where cos_l does (v = +-i); its Taylor
// coefficients grow like a Gaussian of width ~ 1/sqrt(e), hence the weight
// sqrt(e) on that distance in the piece planner.
fn cos_power_regime(c: f32, p: vec4f) -> u32 {
    return select(0u, 2u, c > 0.0);
}
fn cos_power_series(c: S, p: vec4f) -> S {
    return s_pow(c, p.x);
}
fn cos_power_value(c: f32, p: vec4f) -> f32 {
    return select(0.0, pow(c, p.x), c > 0.0);
}
fn cos_power_kinks(p: vec4f) -> vec3f {
    return vec3f(1.0, 0.0, 0.0);
}
fn cos_power_weight(p: vec4f) -> f32 {
    return sqrt(max(p.x, 1.0));
}
