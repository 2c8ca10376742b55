// phase_hg: Henyey-Greenstein, p.x = g.
fn phase_series(omm: S, opm: S, p: vec4f) -> S {
    return hg_series(p.x, omm);
}
fn phase_value(omm: f32, opm: f32, p: vec4f) -> f32 {
    return hg_value(p.x, omm);
}
fn phase_sing(p: vec4f) -> vec2f {
    let s = hg_sing_v(p.x);
    return vec2f(s, 1.0 / s);
}
