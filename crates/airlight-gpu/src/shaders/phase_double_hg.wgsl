// phase_double_hg: w hg(g1) + (1 - w) hg(g2), p = (g1, g2, w).
fn phase_series(omm: S, opm: S, p: vec4f) -> S {
    return s_add(s_scale(hg_series(p.x, omm), p.z), s_scale(hg_series(p.y, omm), 1.0 - p.z));
}
fn phase_value(omm: f32, opm: f32, p: vec4f) -> f32 {
    return hg_value(p.x, omm) * p.z + hg_value(p.y, omm) * (1.0 - p.z);
}
fn phase_sing(p: vec4f) -> vec2f {
    var s = vec2f(3.0e38);
    if (p.z > 0.0) {
        let a = hg_sing_v(p.x);
        s = min(s, vec2f(a, 1.0 / a));
    }
    if (p.z < 1.0) {
        let b = hg_sing_v(p.y);
        s = min(s, vec2f(b, 1.0 / b));
    }
    return s;
}
