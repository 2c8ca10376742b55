// closed_form: isotropic phase, point light: f = 1/(4 pi) and
//   Int_{v_lo}^{v_hi} e^{-H v}/(1 + v^2) dv = G(v_lo) - G(v_hi),
//   G(v) = -e^{-H v} Im[e^w E1(w)],  w = H v + i H,
// the seed's two complex Ei terms (Ei(-w) = -E1(w) - i pi; the i pi parts
// cancel between the two ends), with the exponents folded into E_lo.
fn airlight(j: Job) -> f32 {
    let v_lo = j.geo0.x;
    let v_hi = j.geo0.y;
    let big_h = j.geo0.z;
    let e0 = j.geo1.x + j.geo0.w;
    let g_lo = -e1_scaled_c(vec2f(big_h * v_lo, big_h)).y;
    var val = exp(e0) * g_lo;
    if (v_hi >= 0.0) {
        let g_hi = -e1_scaled_c(vec2f(big_h * v_hi, big_h)).y;
        val = val - exp(e0 - big_h * (v_hi - v_lo)) * g_hi;
    }
    return max(val, 0.0) * FRAC_1_4PI_F;
}
