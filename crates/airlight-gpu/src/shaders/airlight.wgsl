// airlight: the air-light of one Job by piecewise midpoint Taylor series
// against closed-form kernel moments (airlight-core's adaptive method, with a
// planner instead of error-driven subdivision, in f32).
//
//   L = e^{ln_pre} Int_{v_lo}^{v_hi} e^{E_lo - H (v - v_lo)} f(v)/(1 + v^2) dv,
//   f = profile(cos_l) phase(mu)   (the v-side rows of frame.rs's table hold
//                                   for every v > 0; nu = 1/v gives the nu side)
//
// Plan (fixed by the geometry and the generated consts NT, KAPPA, MAXP):
// 1. Split at the profile's kinks (roots of (d_el - c) v^2 + 2 d_c v - (d_el + c));
//    pieces whose midpoint is outside the cone are skipped (cost nothing).
// 2. Grade each kink-free interval: a piece [a, b] has half-width
//    r <= KAPPA/(1+KAPPA) d(a), d = distance to the nearest singularity of f
//    (phase: v = +-i s_phase; cos_l: v = +-i, weighted by the profile), so the
//    Taylor series converges at least like KAPPA^k; and r <= max(1/4, a), which
//    keeps the moment recurrences stable (moments.wgsl).
// 3. The far end v -> inf (t -> inf) is one tail piece in nu = 1/v, [0, b]
//    with b <= min(1/2, KAPPA dist_nu(0)), expanded at nu = 0 (moments by
//    E_n); a finite far end inside the tail is [0, b] minus [0, nu_lo].
// Every exponent is folded into one exp per piece: E_lo - H (a - v_lo) <= 0
// is the kernel's largest value on the piece, so nothing overflows.

const REG_DARK: u32 = 0u;
const REG_FULL: u32 = 1u;
const REG_SMOOTH: u32 = 2u;

fn cos_l_at(nu_side: bool, x: f32, d_el: f32, d_c: f32) -> f32 {
    let x2 = x * x;
    let n = select((x2 - 1.0) * d_el, (1.0 - x2) * d_el, nu_side) + 2.0 * d_c * x;
    return n / (1.0 + x2);
}

// Taylor coefficients of f in s = (x - x0)/scale on a side.
fn f_series(nu_side: bool, x0: f32, scale: f32, regime: u32, j: Job) -> S {
    let x = s_var(x0, scale);
    let x2 = s_mul(x, x);
    let inv_d = s_recip(s_affine(x2, 1.0, 1.0));
    let x2d = s_scale(s_mul(x2, inv_d), 2.0);
    let d2 = s_scale(inv_d, 2.0);
    var omm = x2d;
    var opm = d2;
    if (nu_side) {
        omm = d2;
        opm = x2d;
    }
    let ph = phase_series(omm, opm, j.phase);
    if (regime == REG_FULL) {
        return ph;
    }
    let d_el = j.geo1.y;
    let d_c = j.geo1.z;
    var num = s_affine(x2, d_el, -d_el);
    if (nu_side) {
        num = s_affine(x2, -d_el, d_el);
    }
    num = s_add(num, s_scale(x, 2.0 * d_c));
    let c = s_mul(num, inv_d);
    return s_mul(ph, profile_series(u32(j.geo1.w), c, j.prof));
}

// real roots of a x^2 + b x + c, cancellation-free; (count, r1, r2)
fn quad_roots(a: f32, b: f32, c: f32) -> vec3f {
    if (a == 0.0) {
        if (b == 0.0) {
            return vec3f(0.0);
        }
        return vec3f(1.0, -c / b, 0.0);
    }
    let disc = b * b - 4.0 * a * c;
    if (disc < 0.0) {
        return vec3f(0.0);
    }
    let q = -0.5 * (b + select(-sqrt(disc), sqrt(disc), b >= 0.0));
    if (q == 0.0) {
        return vec3f(1.0, 0.0, 0.0);
    }
    return vec3f(2.0, q / a, c / q);
}

struct Kinks {
    n: i32,
    x: vec4f,
}

// the profile's kinks at v > 0, sorted
fn kinks_v(j: Job) -> Kinks {
    var k: Kinks;
    k.n = 0;
    k.x = vec4f(3.0e38);
    let cs = profile_kinks(u32(j.geo1.w), j.prof);
    let d_el = j.geo1.y;
    let d_c = j.geo1.z;
    for (var i = 0; i < i32(cs.x); i++) {
        let c = select(cs.y, cs.z, i == 1);
        let r = quad_roots(d_el - c, 2.0 * d_c, -(d_el + c));
        for (var m = 0; m < i32(r.x); m++) {
            let v = select(r.y, r.z, m == 1);
            if (v > 0.0 && k.n < 4) {
                k.x[k.n] = v;
                k.n = k.n + 1;
            }
        }
    }
    for (var a = 0; a < 4; a++) {
        for (var b = 0; b < 3 - a; b++) {
            if (k.x[b] > k.x[b + 1]) {
                let t = k.x[b];
                k.x[b] = k.x[b + 1];
                k.x[b + 1] = t;
            }
        }
    }
    return k;
}

// graded pieces of a kink-free interval [lo, hi] of the v side in one regime
fn integrate_v(lo: f32, hi: f32, regime: u32, j: Job, sv: f32, wp: f32, count: ptr<function, i32>) -> f32 {
    let big_h = j.geo0.z;
    var total = 0.0;
    var a = lo;
    loop {
        if (a >= hi || *count >= MAXP) {
            break;
        }
        let d = min(sqrt(a * a + sv * sv), sqrt(a * a + 1.0) / wp);
        let r0 = min(KAPPA * d / (1.0 + KAPPA), max(0.25, a));
        var b = a + 2.0 * r0;
        if (a + 2.5 * r0 >= hi || *count == MAXP - 1) {
            b = hi;
        }
        let r = 0.5 * (b - a);
        let x0 = a + r;
        let c = f_series(false, x0, r, regime, j);
        let m = moments_v(x0, r, big_h);
        total = total + exp(j.geo1.x + j.geo0.w - big_h * (a - j.geo0.x)) * r * s_dot(c, m);
        *count = *count + 1;
        a = b;
    }
    return total;
}

// Int_0^b of the nu-side integrand, expanded at nu = 0
fn tail_piece(b: f32, regime: u32, j: Job) -> f32 {
    let big_h = j.geo0.z;
    let c = f_series(true, 0.0, b, regime, j);
    let m = moments_tail(b, big_h);
    let e = j.geo1.x + j.geo0.w - big_h * (1.0 / b - j.geo0.x);
    return exp(e) * b * s_dot(c, m);
}

fn airlight(j: Job) -> f32 {
    let v_lo = j.geo0.x;
    let unbounded = j.geo0.y < 0.0;
    let v_hi = j.geo0.y;
    let kind = u32(j.geo1.w);
    let d_el = j.geo1.y;
    let d_c = j.geo1.z;
    let sing = phase_sing(j.phase);
    let sv = sing.x;
    let wp = profile_weight(kind, j.prof);
    let ks = kinks_v(j);
    var b_tail = min(0.5, KAPPA * min(sing.y, 1.0 / wp));
    if (ks.n > 0) {
        b_tail = min(b_tail, 0.999 / ks.x[ks.n - 1]);
    }
    let v_t = 1.0 / b_tail;
    var total = 0.0;
    var count = 0;
    var v_end = v_hi;
    if (unbounded || v_hi > 3.0 * v_t) {
        let top = min(b_tail, 1.0 / v_lo);
        let nu_lo = select(1.0 / v_hi, 0.0, unbounded);
        if (nu_lo * 3.0 <= top) {
            let reg = profile_regime(kind, cos_l_at(true, 0.5 * top, d_el, d_c), j.prof);
            if (reg != REG_DARK) {
                total = tail_piece(top, reg, j);
                if (nu_lo > 0.0) {
                    total = total - tail_piece(nu_lo, reg, j);
                }
            }
            v_end = 1.0 / top;
            count = 1;
        }
    }
    var a = v_lo;
    for (var i = 0; i <= ks.n; i++) {
        var b = v_end;
        if (i < ks.n) {
            b = min(ks.x[i], v_end);
        }
        if (b > a) {
            let reg = profile_regime(kind, cos_l_at(false, 0.5 * (a + b), d_el, d_c), j.prof);
            if (reg != REG_DARK) {
                total = total + integrate_v(a, b, reg, j, sv, wp, &count);
            }
            a = b;
        }
    }
    return max(total, 0.0);
}
