// lit_full: the lit pieces of a job when nothing shadows it (eval, and the
// library a user's shader composes: airlight_segment integrates its whole
// segment). airlight.wgsl asks lit_count() for the number of lit pieces of
// the job (0: one, the job's whole range) and lit_y(k) for piece k: its
// y = v - x_ref range and its length in v, dv (< 0: unbounded);
// airlight_api.wgsl calls lit_prepare after the frame. The renderer's
// air-light pass composes lit_shadow.wgsl instead, which serves the lit
// pieces of a shadowed segment from one frame.
fn lit_count() -> i32 {
    return 0;
}

fn lit_y(k: i32) -> vec4f {
    return vec4f(0.0);
}

fn lit_prepare(h: f32, x_h: f32, x_ref: f32, y_lo: f32, y_hi: f32) {
}
