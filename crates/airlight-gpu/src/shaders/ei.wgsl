// ei: the complex exponential integral in f32, exponent folded.
//
// Definition: Ei(z) = -E1(-z) + i pi sgn(Im z), E1(w) = Int_w^inf e^-t/t dt
// (principal branch, cut on the negative real axis; on the positive real
// axis Ei is the real principal value).
//
// What is computed (Pegoraro and Slusallek, JGT 2011, and the seed paper's
// evaluation; regions as in QuantLib `exponentialintegrals.cpp`, radii for f32):
// - |z - x0| < 0.08, x0 = 0.3725074107813666 the real root: Taylor series
//   about x0 (14 mpmath coefficients, x0 split hi + lo, the lo part applied
//   through the derivative), full relative accuracy.
// - |z| <= 2, or |z| < 20 in the wedge Im(z)^2 <= 5 Re(z) around the positive
//   real axis: power series gamma + ln z + sum z^k/(k k!). In the left
//   half-plane its terms cancel (e^|z| down to e^-|z|), hence the radius 2.
// - |z| >= 20 (= 2 - 1.035 ln(eps_f32), the paper's switch): asymptotic series
//   e^z/z sum k!/z^k, truncated at its smallest term or at 3e-8.
// - elsewhere: continued fraction for e^w E1(w), w = -z (modified Lentz).
// Exponent folding: `ei_folded` returns (m, k) with Ei(z) = e^k m, k = max(Re z, 0)
// where the exponential would overflow f32 (|Re z| > 88); `e1_scaled_c`
// returns e^w E1(w), O(1/|w|), for the evaluators.
// Measured error: see docs/gpu.md (tests/ei_accuracy.rs prints it by region).

const EI_X0_HI: f32 = 0.3725074231624603;
const EI_X0_LO: f32 = -1.2381093705826629e-08;
const EI_ROOT_R: f32 = 0.08;
const EI_SERIES_R: f32 = 2.0;
const EI_ASYMP_R: f32 = 20.0;

// sum_{k>=1} z^k / (k k!)
fn ei_power_sum(z: vec2f) -> vec2f {
    var term = z;
    var sum = z;
    for (var k = 2; k < 120; k++) {
        term = c_mul(term, z) / f32(k);
        let add = term / f32(k);
        sum = sum + add;
        if (c_abs(add) <= 2e-8 * c_abs(sum)) {
            break;
        }
    }
    return sum;
}

fn ei_root(z: vec2f) -> vec2f {
    var c = array<f32, 14>(
        0.0, 3.8962157339071672, -3.2816078663985615, 6.522376145438925,
        -12.969697383536516, 27.88629796294205, -62.37880152891542, 143.5349488096751,
        -337.1558271787469, 804.5318399821382, -1943.7966457234988, 4743.765650402431,
        -11673.463991167164, 28926.95530543545);
    // e_hi = z - X0_HI is exact (Sterbenz); the low part enters as the first
    // order correction -X0_LO P'(e_hi), never as a sum of two constants that
    // a shader compiler may reassociate (NIR does) and round away.
    let e = vec2f(z.x - EI_X0_HI, z.y);
    var acc = vec2f(0.0, 0.0);
    var der = vec2f(0.0, 0.0);
    for (var k = 13; k >= 0; k--) {
        der = c_mul(der, e) + acc;
        acc = c_mul(acc, e) + vec2f(c[k], 0.0);
    }
    return acc - EI_X0_LO * der;
}

// e^w E1(w) by the continued fraction 1/(w+1- 1/(w+3- 4/(w+5- ...))).
fn e1s_cf(w: vec2f) -> vec2f {
    return ens_cf(w, 1);
}

// e^w E_n(w) (n = 1, 2, 3; e123.wgsl takes 2 and 3) by the continued
// fraction 1/(w+n - 1 n/(w+n+2 - 2 (n+1)/(w+n+4 - ...))) (DLMF 8.19.17
// contracted), modified Lentz, until a step moves the value by below 3e-8.
fn ens_cf(w: vec2f, n: i32) -> vec2f {
    let tiny = 1e-30;
    var b = w + vec2f(f32(n), 0.0);
    var c = vec2f(1.0 / tiny, 0.0);
    var d = c_recip(b);
    var h = d;
    for (var i = 1; i < 600; i++) {
        let an = -f32(i * (i + n - 1));
        b = b + vec2f(2.0, 0.0);
        d = c_recip(an * d + b);
        c = b + c_div(vec2f(an, 0.0), c);
        if (c_abs(c) < tiny) {
            c = vec2f(tiny, 0.0);
        }
        let del = c_mul(c, d);
        h = c_mul(h, del);
        if (c_abs(del - vec2f(1.0, 0.0)) < 3e-8) {
            break;
        }
    }
    return h;
}

// e^w E1(w) ~ (1/w) sum_k (-1)^k k!/w^k, truncated at the smallest term.
fn e1s_asym(w: vec2f) -> vec2f {
    let inv = c_recip(w);
    var term = vec2f(1.0, 0.0);
    var sum = term;
    var prev = 3.0e38;
    for (var k = 1; k < 60; k++) {
        let next = -f32(k) * c_mul(term, inv);
        let n = c_abs(next);
        if (n >= prev) {
            break;
        }
        prev = n;
        term = next;
        sum = sum + term;
        if (n <= 2e-8 * c_abs(sum)) {
            break;
        }
    }
    return c_mul(sum, inv);
}

// e^w E1(w) for Re w >= 0 (w != 0): what the evaluators call.
fn e1_scaled_c(w: vec2f) -> vec2f {
    let a = c_abs(w);
    if (a >= EI_ASYMP_R) {
        return e1s_asym(w);
    }
    if (a <= EI_SERIES_R) {
        return e1s_series(w);
    }
    return e1s_cf(w);
}

// e^w E1(w) by the power series, E1(w) = -gamma - ln w - sum (-w)^k/(k k!),
// for |w| <= 2 (e1_scaled_c's and e123.wgsl's series region).
fn e1s_series(w: vec2f) -> vec2f {
    let s = ei_power_sum(-w);
    let l = c_log(w);
    let e1 = vec2f(-EULER_F - l.x - s.x, -l.y - s.y);
    return c_mul(c_exp(w), e1);
}

// sgn(Im z) for the i pi term: 0 on the positive real axis, the sign of a
// zero imaginary part elsewhere on the real axis.
fn ei_pi_sign(z: vec2f) -> f32 {
    if (z.y == 0.0) {
        if (z.x > 0.0) {
            return 0.0;
        }
        return select(1.0, -1.0, (bitcast<u32>(z.y) >> 31u) == 1u);
    }
    return sign(z.y);
}

// Ei(z) = e^k m, returned as (m.re, m.im, k).
fn ei_folded(z: vec2f) -> vec3f {
    let a = c_abs(z);
    if (c_abs(vec2f(z.x - EI_X0_HI, z.y)) < EI_ROOT_R) {
        return vec3f(ei_root(z), 0.0);
    }
    let wedge = z.x > 0.0 && z.y * z.y <= 5.0 * z.x;
    if (a < EI_ASYMP_R && (a <= EI_SERIES_R || wedge)) {
        let l = c_log(z);
        return vec3f(vec2f(EULER_F, 0.0) + l + ei_power_sum(z), 0.0);
    }
    var s: vec2f;
    if (a >= EI_ASYMP_R) {
        s = e1s_asym(-z);
    } else {
        s = e1s_cf(-z);
    }
    let ipi = vec2f(0.0, PI_F * ei_pi_sign(z));
    if (z.x > 0.0) {
        // Ei = e^{Re z} (-e^{i Im z} s + i pi sgn e^{-Re z})
        return vec3f(-c_mul(c_cis(z.y), s) + ipi * exp(-z.x), z.x);
    }
    return vec3f(-c_mul(c_exp(z), s) + ipi, 0.0);
}
