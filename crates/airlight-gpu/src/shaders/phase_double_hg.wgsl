// phase_double_hg: w hg(g1) + (1 - w) hg(g2), p = (g1, g2, w).
fn phase_series(omm: S, opm: S, p: vec4f) -> S {
    return s_add(s_scale(hg_series(p.x, omm), p.z), s_scale(hg_series(p.y, omm), 1.0 - p.z));
}
fn phase_value(omm: f32, opm: f32, p: vec4f) -> f32 {
    return hg_value(p.x, omm) * p.z + hg_value(p.y, omm) * (1.0 - p.z);
}
fn phase_sing_v(p: vec4f) -> f32 {
    var s = 1.0;
    if (p.z > 0.0) {
        s = min(s, hg_sing_v(p.x));
    }
    if (p.z < 1.0) {
        s = min(s, hg_sing_v(p.y));
    }
    return s;
}
