// profile_table: a tabulated (IES) profile (table.wgsl) in the air-light's
// planner. Argument m = 1 - cos_l (airlight.wgsl's profile_arg_at, the cone's
// centred form); p = (base of the table's records, n, cos below which it is
// dark, 0). Regimes: 0 dark, 3 + i the cubic of interval i (so a piece's
// cubic is chosen once, by the planner, not per node). Kinks: every knot;
// the planner walks them in order along the ray (airlight.wgsl,
// integrate_knots), so profile_kinks reports none. The cubic in m is a
// polynomial: its only singularities on the v side are those of
// m(v) = (A (v - x_c)^2 + K)/(1 + v^2), poles of order 3 at v = +-i, weighted
// like cos^3 (sqrt(3)) in the grading.
fn table_regime(m: f32, p: vec4f) -> u32 {
    let i = tab_interval(u32(p.x), m);
    return select(3u + u32(max(i, 0)), 0u, i < 0);
}
fn table_series(m: S, p: vec4f, reg: u32) -> S {
    let base = u32(p.x);
    let i = reg - 3u;
    let k = tab_knot(base, i);
    let b = tab_coef(base, i).x;
    let t = s_affine(m, -1.0, k.x);
    var r = s_affine(t, b, k.w);
    r = s_affine(s_mul(r, t), 1.0, k.z);
    return s_affine(s_mul(r, t), 1.0, k.y);
}
fn table_value(m: f32, p: vec4f, reg: u32) -> f32 {
    if (reg < 3u) {
        return 0.0;
    }
    return tab_cubic(u32(p.x), reg - 3u, m);
}
fn table_kinks(p: vec4f) -> vec3f {
    return vec3f(0.0);
}
fn table_weight(p: vec4f) -> f32 {
    return 1.7320508;
}
fn table_nknots(p: vec4f) -> u32 {
    return tab_n(u32(p.x));
}
fn table_knot(p: vec4f, i: u32) -> f32 {
    return tab_knot(u32(p.x), i).x;
}
fn table_above(p: vec4f, m: f32) -> u32 {
    return tab_above(u32(p.x), m);
}
fn table_gap(p: vec4f, g: i32) -> u32 {
    let i = tab_gap_interval(u32(p.x), g);
    return select(3u + u32(max(i, 0)), 0u, i < 0);
}
