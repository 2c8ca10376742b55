// series: truncated Taylor series in f32, NT coefficients (NT is a generated
// const). S (`alias S = array<f32, NT>`, generated) holds c_0 .. c_{NT-1} of
// f(x0 + e) = sum c_k e^k + O(e^NT).
// The operations over all coefficients (s_add, s_scale, s_mul, s_recip,
// s_pow, s_dot) are generated straight-line for NT (shader.rs's
// `series_ops`): products are truncated Cauchy products; reciprocal and power
// use the recurrences from differentiating q b = 1 and a y' = p a' y (Knuth,
// TAOCP vol. 2, 4.7), each O(NT^2) and dividing only by c_0. The same algebra
// as airlight-core's `series.rs`, in f32. Written as loops, lavapipe kept the
// arrays in memory indexed per lane; with constant indices they are
// registers (stage_timing: the frame pass 15-20% faster).

fn s_const(c: f32) -> S {
    var r: S;
    r[0] = c;
    return r;
}

// the variable x = x0 + scale s, as a series in s
fn s_var(x0: f32, scale: f32) -> S {
    var r: S;
    r[0] = x0;
    r[1] = scale;
    return r;
}

// c a + d
fn s_affine(a: S, c: f32, d: f32) -> S {
    var r = s_scale(a, c);
    r[0] = r[0] + d;
    return r;
}
