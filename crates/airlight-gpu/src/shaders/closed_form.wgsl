// closed_form: a point light in an isotropic, a Rayleigh or a Schlick
// medium (the generated `CLOSED_PHASE`, 0, 1 or 2, says which;
// shader::closed_consts; Schlick only for |k| <= 0.9, shader::SCHLICK_CLOSED_MAX_K).
//
// Isotropic: f = 1/(4 pi) and
//   Int_{v_lo}^{v_hi} e^{-H v}/(1 + v^2) dv = G(v_lo) - G(v_hi),
//   G(v) = -e^{-H v} Im[e^w E1(w)],  w = H v + i H,
// the seed's two complex Ei terms (Ei(-w) = -E1(-w) - i pi; the i pi parts
// cancel between the two ends), with the exponents folded into E_lo.
//
// Rayleigh (also Cornette-Shanks at g = 0): f/(1 + v^2) = (3/(8 pi)) R(v),
// R = (1 + v^4)/(1 + v^2)^3 = 2 Re[c_1/(v+i) + c_2/(v+i)^2 + c_3/(v+i)^3],
// c_1 = 3i/8, c_2 = 1/8, c_3 = -i/4 (airlight-core's eval/closed_form.rs), so
//   G(v) = e^{-H v} T(v),  T(v) = 2 (-a_1 Im S_1 + a_2 Re(q S_2) + a_3 Im(q^2 S_3)),
// S_n = e^w E_n(w) at w = H (v + i) (e123.wgsl), q = 1/(v + i),
// a = (3/8, 1/8, 1/4). (The isotropic G is the same with T = -Im S_1 and
// the prefactor 1/(4 pi).)
//
// Schlick ((1 - k^2)/(4 pi (1 - k mu)^2)): f/(1 + v^2) = (1/(4 pi)) s^2 (1 + v^2)/(v^2 + s^2)^2,
// s = sqrt((1 - k)/(1 + k)), double poles at +- i s: by partial fractions
//   T(v) = 2 (-b_1 Im S_1 + b_2 Re(q S_2)),  b_1 = (1 + s^2)/(4 s), b_2 = (s^2 - 1)/4,
// at w = H (v + i s), q = 1/(v + i s) (S_1, S_2: e123.wgsl's s12). The two
// terms are larger than T by about 1/s^2 (or s^2) far from the poles, so
// the f32 error grows with |k| (measured: docs/gpu.md), hence the gate.
//
// The difference cancels when the segment is short in v (a segment far from
// the light aimed nearly at it: dv = 1e-4 v_lo loses four digits, dv below
// 1e-7 v_lo everything). There, with c the midpoint and r = dv/2 the
// half-width (dv from the host in f64, job.wgsl), 8-point Gauss-Legendre on
// g(s) = e^{-H r (1 + s)} p(c + r s), s in [-1, 1], p = 1/(1 + v^2) or R, is
// used when
//   r <= sqrt(1 + c^2) / 4  and  H r <= 1.
// (Schlick: r <= sqrt(s^2 + c^2)/4, the poles +- i s at distance >= 4 r.)
// Error (gauss.wgsl, rho = 4): the poles c +- i of g lie at distance
// >= 4 r from c, outside E_4 (semi-major axis 2.125 r), where
// |1 + z^2| >= (1 + c^2)(1 - 2.125/4)^2 on E_4 and |1 + v^2| <= (1 + c^2)(1 + 1/4)^2
// on [-1, 1]; Re z >= -2.125 on E_4, so |e^{-H r (1 + z)}| <= e^{1.125 H r}
// against e^{-2 H r} on [-1, 1]. Isotropic: M / min_[-1,1] |g| <= 7.1 e^{3.125 H r} <= 161,
// the integral is >= 2 min |g|, and the relative error is
// <= (64/15) 161 4^{-16} / (15 * 2) = 5.3e-9, below f32's rounding.
// Rayleigh: R = 1/q - 2 z^2/q^3 (q = 1 + z^2), |z|^2 <= 2.35 (1 + c^2) on E_4
// (|z| <= |c| + 0.53 sqrt(1 + c^2)), so |R| <= 448/(1 + c^2) there, while
// R >= 1/(2 (1 + v^2)) >= 0.32/(1 + c^2) on [-1, 1] (1 + v^4 >= (1 + v^2)^2/2):
// M / min <= 1400 e^{3.125 H r} <= 3.2e4 and the relative error <= 1.1e-6.
// Schlick: |v^2 + s^2| >= 0.22 (c^2 + s^2) on E_4, <= 1.5625 (c^2 + s^2) on
// [-1, 1], so M / min <= 50.6 (1 + |z|^2)/(1 + v^2) e^{3.125 H r}; with
// A = sqrt(c^2 + s^2), |z| <= 1.53 A on E_4, and either |c| >= A/2, so
// |v| >= A/4 on [-1, 1] and the ratio is <= (1 + 2.35 A^2)/(1 + A^2/16) < 37.6,
// or A^2 < 4 s^2/3 and it is <= 1 + 3.13 s^2 <= 60.5 for |k| <= 0.9
// (s^2 <= 19): M / min <= 7.0e4 and the relative error <= 2.3e-6.
// Outside that region the isotropic closed form loses at most a factor 2.5
// to cancellation (the far end's term is at most 0.4 of the near end's:
// e^{-2 H r} <= e^{-2} or dv >= sqrt(1 + c^2)/2), so its f32 error stays
// ~1e-6; Rayleigh's, measured, as docs/gpu.md says.
const FRAC_3_8PI_F: f32 = 0.119366207318921501;

// the closed form's rational factor p(v) (s: the poles' distance, +- i s):
// 1/(1 + v^2), Rayleigh's R(v) as (1 - 2 (v/q)^2)/q, Schlick's
// s^2 (1 + v^2)/(v^2 + s^2)^2 as s^2 (1 + (1 - s^2)/d)/d; finite for every v
fn closed_p(v: f32, s: f32) -> f32 {
    if (CLOSED_PHASE == 2u) {
        let d = v * v + s * s;
        return s * s * (1.0 + (1.0 - s * s) / d) / d;
    }
    let q = 1.0 + v * v;
    if (CLOSED_PHASE == 1u) {
        let x = v / q;
        return (1.0 - 2.0 * x * x) / q;
    }
    return 1.0 / q;
}

// T(v) at w = H (v + i s): G(v) = e^{-H v} T(v) in the prefactor's units
fn closed_t(v: f32, big_h: f32, s: f32) -> f32 {
    let w = vec2f(big_h * v, big_h * s);
    if (CLOSED_PHASE == 1u) {
        let e = s123(w);
        let q = c_recip(vec2f(v, 1.0));
        let qs2 = c_mul(q, e[1]);
        let q2s3 = c_mul(c_mul(q, q), e[2]);
        return 2.0 * (-0.375 * e[0].y + 0.125 * qs2.x + 0.25 * q2s3.y);
    }
    if (CLOSED_PHASE == 2u) {
        let e = s12(w);
        let q = c_recip(vec2f(v, s));
        let qs2 = c_mul(q, e[1]);
        return 2.0 * (-0.25 * (1.0 + s * s) / s * e[0].y + 0.25 * (s * s - 1.0) * qs2.x);
    }
    return -e1_scaled_c(w).y;
}

// the prefactor: 1/(4 pi), or Rayleigh's 3/(8 pi)
fn closed_pref() -> f32 {
    return select(FRAC_1_4PI_F, FRAC_3_8PI_F, CLOSED_PHASE == 1u);
}

// the poles' distance s: 1, or Schlick's sqrt((1 - k)/(1 + k))
fn closed_s(j: Job) -> f32 {
    if (CLOSED_PHASE == 2u) {
        let k = j.phase.x;
        return sqrt((1.0 - k) / (1.0 + k));
    }
    return 1.0;
}

fn closed_form_gauss(j: Job, ps: f32) -> f32 {
    let big_h = j.geo0.z;
    let r = 0.5 * j.geo3.y;
    let c = j.geo0.x + r;
    var sum = 0.0;
    for (var k = 0; k < 4; k++) {
        let s = GL8_X[k];
        let vp = c + r * s;
        let vm = c - r * s;
        sum = sum + GL8_W[k] * (exp(-big_h * r * (1.0 + s)) * closed_p(vp, ps) + exp(-big_h * r * (1.0 - s)) * closed_p(vm, ps));
    }
    return exp(j.geo1.x + j.geo0.w) * r * sum;
}

fn airlight(j: Job) -> f32 {
    let v_lo = j.geo0.x;
    let v_hi = j.geo0.y;
    let big_h = j.geo0.z;
    let ps = closed_s(j);
    if (v_hi >= 0.0) {
        let r = 0.5 * j.geo3.y;
        let c = v_lo + r;
        if (r <= 0.25 * sqrt(ps * ps + c * c) && big_h * r <= 1.0) {
            return max(closed_form_gauss(j, ps), 0.0) * closed_pref();
        }
    }
    let e0 = j.geo1.x + j.geo0.w;
    let g_lo = closed_t(v_lo, big_h, ps);
    var val = exp(e0) * g_lo;
    if (v_hi >= 0.0) {
        let g_hi = closed_t(v_hi, big_h, ps);
        val = val - exp(e0 - big_h * (v_hi - v_lo)) * g_hi;
    }
    return max(val, 0.0) * closed_pref();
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

