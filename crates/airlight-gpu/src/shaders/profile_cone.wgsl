// profile_cone: glTF KHR_lights_punctual spot attenuation s^2,
// s = clamp((cos_l - cos_o)/(cos_i - cos_o), 0, 1); p = (cos_i, cos_o).
// Kinks at cos_l = cos_o and cos_l = cos_i; the smooth branch is a
// polynomial in cos_l (singular only at v = +-i).
fn cone_regime(c: f32, p: vec4f) -> u32 {
    if (c <= p.y) {
        return 0u;
    }
    if (c >= p.x) {
        return 1u;
    }
    return 2u;
}
fn cone_series(c: S, p: vec4f) -> S {
    let inv = 1.0 / (p.x - p.y);
    let s = s_affine(c, inv, -p.y * inv);
    return s_mul(s, s);
}
fn cone_value(c: f32, p: vec4f) -> f32 {
    let s = clamp((c - p.y) / (p.x - p.y), 0.0, 1.0);
    return s * s;
}
fn cone_kinks(p: vec4f) -> vec3f {
    return vec3f(2.0, p.y, p.x);
}
fn cone_weight(p: vec4f) -> f32 {
    return 1.0;
}
