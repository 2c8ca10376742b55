// profile_cos_power: max(cos_l, 0)^e, p.x = e. Kink at cos_l = 0. The smooth
// branch c^e has poles of order e where cos_l does (v = +-i); its Taylor
// coefficients grow like a Gaussian of width ~ 1/sqrt(e), hence the weight
// sqrt(e) on that distance in the piece planner.
fn cos_power_regime(c: f32, p: vec4f) -> u32 {
    return select(0u, 2u, c > 0.0);
}
// Exponents 1 to 4 by straight-line products: the power recurrence divides
// by c_0 and blows up where cos_l has a zero close to the expansion point
// (a spot seen nearly edge-on), which products do not mind. Higher powers
// use the recurrence (their value near such a zero is negligible).
// (Products in a loop were miscompiled on lavapipe: see docs/gpu.md.)
fn cos_power_series(c: S, p: vec4f, reg: u32) -> S {
    let e = p.x;
    if (e == 1.0) {
        return c;
    }
    if (e == 2.0) {
        return s_mul(c, c);
    }
    if (e == 3.0) {
        return s_mul(s_mul(c, c), c);
    }
    if (e == 4.0) {
        let c2 = s_mul(c, c);
        return s_mul(c2, c2);
    }
    return s_pow(c, e);
}
fn cos_power_value(c: f32, p: vec4f, reg: u32) -> f32 {
    return select(0.0, pow(c, p.x), c > 0.0);
}
fn cos_power_kinks(p: vec4f) -> vec3f {
    return vec3f(1.0, 0.0, 0.0);
}
fn cos_power_weight(p: vec4f) -> f32 {
    return sqrt(max(p.x, 1.0));
}
