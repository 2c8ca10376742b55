// closed_form: isotropic phase, point light: f = 1/(4 pi) and
//   Int_{v_lo}^{v_hi} e^{-H v}/(1 + v^2) dv = G(v_lo) - G(v_hi),
//   G(v) = -e^{-H v} Im[e^w E1(w)],  w = H v + i H,
// the seed's two complex Ei terms (Ei(-w) = -E1(w) - i pi; the i pi parts
// cancel between the two ends), with the exponents folded into E_lo.
//
// The difference cancels when the segment is short in v (a segment far from
// the light aimed nearly at it: dv = 1e-4 v_lo loses four digits, dv below
// 1e-7 v_lo everything). There, with c the midpoint and r = dv/2 the
// half-width (dv from the host in f64, job.wgsl), 8-point Gauss-Legendre on
// g(s) = e^{-H r (1 + s)} / (1 + (c + r s)^2), s in [-1, 1], is used when
//   r <= sqrt(1 + c^2) / 4  and  H r <= 1.
// Error (gauss.wgsl, rho = 4): the poles c +- i of g lie at distance
// >= 4 r from c, outside E_4 (semi-major axis 2.125 r), where
// |1 + z^2| >= (1 + c^2)(1 - 2.125/4)^2 on E_4 and |1 + v^2| <= (1 + c^2)(1 + 1/4)^2
// on [-1, 1]; Re z >= -2.125 on E_4, so |e^{-H r (1 + z)}| <= e^{1.125 H r}
// against e^{-2 H r} on [-1, 1]. Hence M / min_[-1,1] |g| <= 7.1 e^{3.125 H r} <= 161,
// the integral is >= 2 min |g|, and the relative error is
// <= (64/15) 161 4^{-16} / (15 * 2) = 5.3e-9, below f32's rounding.
// Outside that region the closed form loses at most a factor 2.5 to
// cancellation (the far end's term is at most 0.4 of the near end's:
// e^{-2 H r} <= e^{-2} or dv >= sqrt(1 + c^2)/2), so its f32 error stays ~1e-6.
fn closed_form_gauss(j: Job) -> f32 {
    let big_h = j.geo0.z;
    let r = 0.5 * j.geo3.y;
    let c = j.geo0.x + r;
    var sum = 0.0;
    for (var k = 0; k < 4; k++) {
        let s = GL8_X[k];
        let vp = c + r * s;
        let vm = c - r * s;
        sum = sum + GL8_W[k] * (exp(-big_h * r * (1.0 + s)) / (1.0 + vp * vp) + exp(-big_h * r * (1.0 - s)) / (1.0 + vm * vm));
    }
    return exp(j.geo1.x + j.geo0.w) * r * sum;
}

fn airlight(j: Job) -> f32 {
    let v_lo = j.geo0.x;
    let v_hi = j.geo0.y;
    let big_h = j.geo0.z;
    if (v_hi >= 0.0) {
        let r = 0.5 * j.geo3.y;
        let c = v_lo + r;
        if (r <= 0.25 * sqrt(1.0 + c * c) && big_h * r <= 1.0) {
            return max(closed_form_gauss(j), 0.0) * FRAC_1_4PI_F;
        }
    }
    let e0 = j.geo1.x + j.geo0.w;
    let g_lo = -e1_scaled_c(vec2f(big_h * v_lo, big_h)).y;
    var val = exp(e0) * g_lo;
    if (v_hi >= 0.0) {
        let g_hi = -e1_scaled_c(vec2f(big_h * v_hi, big_h)).y;
        val = val - exp(e0 - big_h * (v_hi - v_lo)) * g_hi;
    }
    return max(val, 0.0) * FRAC_1_4PI_F;
}

// the three channels of ch, one closed form each (once when the channels
// agree: grey); the job's geometry is shared
fn airlight_rgb(j: Job, ch: Chan) -> vec3f {
    var out = vec3f(0.0);
    var jc = j;
    // (nch >= 1: the exit test at the end, segment_entry.wgsl's loop_note)
    let nch = chan_count(ch);
    var i = 0;
    loop {
        jc.geo0.z = ch.h[i];
        jc.geo0.w = ch.e_lo[i];
        jc.geo1.x = ch.ln_pre[i];
        out[i] = airlight(jc);
        i = i + 1;
        if (i >= nch) {
            break;
        }
    }
    return select(out, vec3f(out.x), nch == 1);
}

