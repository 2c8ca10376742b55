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
    return select(0.0, cos_power_pow(c, p.x), c > 0.0);
}
// c^e for c > 0. Where every exponent of the scene is an integer in 1..=16
// (the generated COS_POWER_INT: shader.rs's Variant::cos_power_int), by
// binary powering: c^2, c^4, c^8 by squaring and the product of the powers
// e's bits select, or c^16. With u = 2^-24 (half an ulp), each squaring
// doubles the relative error it is given and adds u (c^8: 7 u) and each
// product adds u: relative error at most 15 u = 9e-7 (e = 15, 16). Else pow
// (exp2 of log2), which costs lavapipe about a tenth of a frame of the
// stage (docs/gpu.md).
fn cos_power_pow(c: f32, e: f32) -> f32 {
    if (COS_POWER_INT) {
        let n = u32(e);
        let c2 = c * c;
        let c4 = c2 * c2;
        let c8 = c4 * c4;
        var r = select(1.0, c, (n & 1u) != 0u);
        r = select(r, r * c2, (n & 2u) != 0u);
        r = select(r, r * c4, (n & 4u) != 0u);
        r = select(r, r * c8, (n & 8u) != 0u);
        return select(r, c8 * c8, n == 16u);
    }
    return pow(c, e);
}
fn cos_power_kinks(p: vec4f) -> vec3f {
    return vec3f(1.0, 0.0, 0.0);
}
fn cos_power_weight(p: vec4f) -> f32 {
    return sqrt(max(p.x, 1.0));
}
