// e123: the scaled exponential integrals S_n(w) = e^w E_n(w), n = 1, 2, 3,
// in f32 for Re w >= 0, w != 0 (the Rayleigh closed form's arguments
// w = H (v + i), and S_1, S_2 at Schlick's w = H (v + i s): closed_form.wgsl),
// as airlight-core's `special::e123_scaled`:
//
// - |w| <= 2: S_1 by ei.wgsl's power series (e1_scaled_c's), then upward
//   n S_{n+1} = 1 - w S_n. Each step multiplies the error by at most |w|/n
//   <= 2, so S_3 keeps about 4x S_1's error.
// - |w| > 2: S_3 (s12: S_2) by its continued fraction 1/(w+3 - 1*3/(w+5 - 2*4/(w+7 - ...)))
//   (DLMF 8.19.17 contracted; ei.wgsl's ens_cf, modified Lentz, stopping
//   where a step moves the value by below 3e-8), then downward
//   S_2 = (1 - 2 S_3)/w, S_1 = (1 - S_2)/w, where the error shrinks by
//   n/|w| < 1 a step. (Upward from E1's continued fraction would lose
//   |w|^2/2 in S_3: 200x at |w| = 20; and E_3's asymptotic series reaches
//   only 5e-6 at |w| = 20, its smallest term, so the fraction runs to the
//   end, in few steps where |w| is large.)
//
// Measured (tests/eval_accuracy.rs's Rayleigh closed-form cases against the
// core in f64): see docs/gpu.md.

// [S_1, S_2, S_3] at w (Re w >= 0, w != 0).
fn s123(w: vec2f) -> array<vec2f, 3> {
    if (c_abs(w) <= EI_SERIES_R) {
        // (the series alone, not e1_scaled_c: lavapipe runs every branch)
        let s1 = e1s_series(w);
        let s2 = vec2f(1.0, 0.0) - c_mul(w, s1);
        let s3 = 0.5 * (vec2f(1.0, 0.0) - c_mul(w, s2));
        return array<vec2f, 3>(s1, s2, s3);
    }
    let s3 = ens_cf(w, 3);
    let iw = c_recip(w);
    let s2 = c_mul(vec2f(1.0, 0.0) - 2.0 * s3, iw);
    let s1 = c_mul(vec2f(1.0, 0.0) - s2, iw);
    return array<vec2f, 3>(s1, s2, s3);
}

// [S_1, S_2] at w (Re w >= 0, w != 0): s123's regions, E_2's continued
// fraction 1/(w+2 - 1*2/(w+4 - 2*3/(w+6 - ...))) and one step down
// outside |w| <= 2.
fn s12(w: vec2f) -> array<vec2f, 2> {
    if (c_abs(w) <= EI_SERIES_R) {
        let s1 = e1s_series(w);
        return array<vec2f, 2>(s1, vec2f(1.0, 0.0) - c_mul(w, s1));
    }
    let s2 = ens_cf(w, 2);
    return array<vec2f, 2>(c_mul(vec2f(1.0, 0.0) - s2, c_recip(w)), s2);
}
