// profile_cone: glTF KHR_lights_punctual spot attenuation s^2,
// s = clamp((cos_l - cos_o)/(cos_i - cos_o), 0, 1), in 1 - cos form end to end:
// the argument m = 1 - cos_l (airlight.wgsl's profile_arg_at) and
// p = (1 - cos_i, 1 - cos_o) = (2 sin^2(inner/2), 2 sin^2(outer/2)) from the
// host in f64, s = (p.y - m)/(p.y - p.x): a 0.001 degree cone has 1 - cos =
// 1.5e-10, which a cosine in f32 rounds to 0. Kinks at m = p.y and m = p.x;
// the smooth branch is a polynomial in m (singular only at v = +-i).
fn cone_regime(m: f32, p: vec4f) -> u32 {
    if (m >= p.y) {
        return 0u;
    }
    if (m <= p.x) {
        return 1u;
    }
    return 2u;
}
fn cone_series(m: S, p: vec4f, reg: u32) -> S {
    let inv = 1.0 / (p.y - p.x);
    let s = s_affine(m, -inv, p.y * inv);
    return s_mul(s, s);
}
fn cone_value(m: f32, p: vec4f, reg: u32) -> f32 {
    let s = clamp((p.y - m) / (p.y - p.x), 0.0, 1.0);
    return s * s;
}
fn cone_kinks(p: vec4f) -> vec3f {
    return vec3f(2.0, p.y, p.x);
}
fn cone_weight(p: vec4f) -> f32 {
    return 1.0;
}
