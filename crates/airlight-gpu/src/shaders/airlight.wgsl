// airlight: the air-light of one Job: per kink-free piece of the v side a
// Gauss-Legendre rule, the tail t -> inf one midpoint Taylor series against
// closed-form kernel moments (airlight-core's method, with a planner instead
// of error-driven subdivision, in f32).
//
//   L = e^{ln_pre} Int_{v_lo}^{v_hi} e^{E_lo - H (v - v_lo)} f(v)/(1 + v^2) dv,
//   f = profile(cos_l) phase(mu)   (the v-side rows of frame.rs's table hold
//                                   for every v > 0; nu = 1/v gives the nu side)
//
// Plan (fixed by the geometry and the generated consts NT, KAPPA, MAXP, GLH):
// 1. Split at the profile's kinks; pieces whose midpoint is outside the cone
//    are skipped (cost nothing).
// 2. Grade each kink-free interval: a piece [a, b] has half-width
//    r <= KAPPA/(1+KAPPA) d(a), d = distance to the nearest singularity of f
//    (phase: v = +-i s_phase; cos_l and the kernel's 1/(1+v^2): v = +-i,
//    weighted by the profile), r <= max(1/4, a), and H r <= 1.
//    Each piece: the 2 GLH-point Gauss-Legendre rule (GL_X, GL_W, generated:
//    n = 6 for tolerances >= 1e-3 (KAPPA = 0.25), 8 for >= 1e-5, else 10
//    (KAPPA = 0.3)) on e^{-H (v - a)} f / (1 + v^2).
//    Error (Bernstein ellipse, Trefethen ATAP thm 19.3): in the piece's
//    variable z (v = centre + r z) every singularity lies at distance
//    D >= (1 + KAPPA)/(1.25 KAPPA) (4 for KAPPA = 0.25, 3.47 for 0.3: the
//    distance grows from a to the centre; an interval's last piece may be
//    1.25 r0 wide), so g is analytic on E_rho for every rho whose semi-major
//    axis s = (rho + 1/rho)/2 is below D, and
//    |I - Q_n| <= (64/15) M rho^{-2n} / (rho^2 - 1), M = max over E_rho of |g|,
//    while I >= 2 min over [-1, 1] of g (g > 0). With F = (1 + 1/D)/(1 - s/D),
//    M / min g is at most the product of the kernel's F^2, HG's F^3
//    (Rayleigh, Schlick, isotropic less), cos^e's e^{0.9 sqrt(e)} (37 for
//    e = 16) and the exponential's e^{(1 + s) H r}, H r <= 1. Minimised over
//    rho, the relative error per piece, hence for the sum of the (positive)
//    pieces, is at most 2.5e-4 for n = 6 (rho = 5.49, D = 4), 2.8e-6 for n = 8
//    and 3.6e-9 for n = 10 (rho = 5.15 and 5.41, D = 3.47), for HG x cos^16
//    (rho = 4, s = 2.125, gives 1.1e-5 for n = 8). (A piece forced to the end
//    of its interval by the MAXP cap is not covered by this bound.) A table's
//    cubics take n >= 8 (docs/gpu.md). The bounds on |g| over the whole
//    ellipse are pessimistic: measured errors are far smaller
//    (docs/gpu.md). The cost per piece is 2 GLH evaluations of f, no series.
// 3. The far end v -> inf (t -> inf) is one tail piece in nu = 1/v, [0, b]
//    with b <= min(1/2, KAPPA dist_nu(0)), expanded at nu = 0 (moments by
//    E_n: e^{-H/nu} has an essential singularity at nu = 0, where a Gauss
//    rule would not converge geometrically); a finite far end inside the
//    tail is [0, b] minus [0, nu_lo].
// Every exponent is folded into one exp per piece: E_lo - H (a - v_lo) <= 0
// is the kernel's largest value on the piece, so nothing overflows.
// The planner works in y = v - x_ref (job.wgsl): the cone's kinks and pieces
// are offsets from the crossing of its axis plane, and a cone is evaluated
// from 1 - cos_l = (A (v - x_c)^2 + K)/(1 + v^2) (sum of non-negative terms)
// against 1 - cos of its angles, so that a 0.001 degree cone keeps its digits.
// Each profile takes its natural argument (profile_arg_*): cos_l for cos^e,
// 1 - cos_l for the cone.

// where the v pieces of a job without a tail stop (tail_plan)
const V_END: f32 = 1e18;

const REG_DARK: u32 = 0u;
const REG_FULL: u32 = 1u;
const REG_SMOOTH: u32 = 2u;

fn cos_l_at(nu_side: bool, x: f32, d_el: f32, d_c: f32) -> f32 {
    let x2 = x * x;
    let n = select((x2 - 1.0) * d_el, (1.0 - x2) * d_el, nu_side) + 2.0 * d_c * x;
    return n / (1.0 + x2);
}

// the cone (kind 2) and a tabulated profile (kind 3) take m = 1 - cos_l in
// the centred form; cos^e takes cos_l
fn omc_form(j: Job) -> bool {
    let k = u32(j.geo1.w);
    return k == 2u || k == 3u;
}

// the profile's argument at v = x_ref + y (v side) or at nu = y (nu side):
// 1 - cos_l for the cone and a table, cos_l otherwise
fn profile_arg_at(nu_side: bool, y: f32, j: Job) -> f32 {
    if (!omc_form(j)) {
        return cos_l_at(nu_side, select(j.geo2.x + y, y, nu_side), j.geo1.y, j.geo1.z);
    }
    let a = j.geo2.w;
    if (nu_side) {
        return ((2.0 - a) * y * y - 2.0 * j.geo1.z * y + a) / (1.0 + y * y);
    }
    let x = j.geo2.x + y;
    let dl = y - j.geo3.z;
    return (a * dl * dl - 2.0 * j.geo3.w * x + j.geo3.x) / (1.0 + x * x);
}

// profile_arg_at on the v side with 1 / (1 + v^2) given (the nodes of a
// Gauss piece, which have it already)
fn profile_arg_v(y: f32, inv: f32, j: Job) -> f32 {
    let x = j.geo2.x + y;
    if (!omc_form(j)) {
        return ((x * x - 1.0) * j.geo1.y + 2.0 * j.geo1.z * x) * inv;
    }
    let dl = y - j.geo3.z;
    return (j.geo2.w * dl * dl - 2.0 * j.geo3.w * x + j.geo3.x) * inv;
}

// Taylor coefficients of f in s, at v = x_ref + y0 + scale s (v side) or
// nu = y0 + scale s (nu side).
fn f_series(nu_side: bool, y0: f32, scale: f32, regime: u32, j: Job) -> S {
    let x = s_var(select(j.geo2.x + y0, y0, nu_side), scale);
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
    var num: S;
    if (omc_form(j)) {
        // 1 - cos_l
        let a = j.geo2.w;
        if (nu_side) {
            num = s_add(s_affine(x2, 2.0 - a, a), s_scale(x, -2.0 * d_c));
        } else {
            let dl = s_var(y0 - j.geo3.z, scale);
            num = s_add(s_affine(s_mul(dl, dl), a, j.geo3.x), s_scale(x, -2.0 * j.geo3.w));
        }
    } else {
        num = s_affine(x2, d_el, -d_el);
        if (nu_side) {
            num = s_affine(x2, -d_el, d_el);
        }
        num = s_add(num, s_scale(x, 2.0 * d_c));
    }
    let c = s_mul(num, inv_d);
    return s_mul(ph, profile_series(u32(j.geo1.w), c, j.prof, regime));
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

// the offsets y = v - x_ref where 1 - cos_l = c (a cone's or a table's
// kink), from whichever of two forms of the quadratic cancels less: in
// dl = v - x_c the roots of
//   (A - c) dl^2 - 2 (c x_c + w) dl + (K - c (1 + x_c^2)) = 0,  y = dl + (x_c - x_ref)
// (exact for roots near the crossing x_c), or in v itself
//   (A - c) v^2 - 2 (A x_c + w) v + (A x_c^2 + K - c) = 0,  y = v - x_ref
// (for roots far from it: with x_c = 27000 and a ray within 5e-5 rad of the
// axis, the first form's b^2 and 4 a c agreed to 5e-8 of their size and its
// roots were garbage, a cone 20% off). Each form's loss is the smaller of
// |disc| / (b^2 + |4 a c|) and, for the second, |a0| / (A x_c^2 + K + c)
// (its constant term's own cancellation, which sets the smaller root)
// (count, y1, y2)
fn omc_roots(c: f32, j: Job) -> vec3f {
    let x_c = j.geo2.x + j.geo3.z;
    let a = j.geo2.w - c;
    let b1 = -2.0 * (c * x_c + j.geo3.w);
    let c1 = j.geo3.x - c * (1.0 + x_c * x_c);
    let ax2 = j.geo2.w * x_c * x_c;
    let b2 = -2.0 * (j.geo2.w * x_c + j.geo3.w);
    let c2 = ax2 + j.geo3.x - c;
    let q1 = abs(b1 * b1 - 4.0 * a * c1) / max(b1 * b1 + abs(4.0 * a * c1), 1e-38);
    let q2 = min(abs(b2 * b2 - 4.0 * a * c2) / max(b2 * b2 + abs(4.0 * a * c2), 1e-38),
        abs(c2) / max(ax2 + j.geo3.x + c, 1e-38));
    if (q2 > q1) {
        let r = quad_roots(a, b2, c2);
        return vec3f(r.x, r.y - j.geo2.x, r.z - j.geo2.x);
    }
    let r = quad_roots(a, b1, c1);
    return vec3f(r.x, r.y + j.geo3.z, r.z + j.geo3.z);
}

struct Kinks {
    n: i32,
    x: vec4f,
}

// the tail of a job (tail_plan) and where its v pieces end
struct TailPlan {
    // tail pieces: 0 (none, or dark), 1 ([0, top]) or 2 ([0, top] minus [0, nu_lo])
    n: i32,
    top: f32,
    nu_lo: f32,
    reg: u32,
    // the v pieces end at y_end; count: the pieces the tail counts for (MAXP)
    y_end: f32,
    count: i32,
    // the profile's kinks (kinks_v), the phase's singularity distance and
    // the profile's weight (phase_sing, profile_weight), for airlight_body
    ks: Kinks,
    sv: f32,
    wp: f32,
}

// the profile's kinks at v > 0 as offsets y = v - x_ref, sorted. A cone's
// kinks 1 - cos_l = c solve, in dl = v - x_c,
//   (A - c) dl^2 - 2 (c x_c + w) dl + (K - c (1 + x_c^2)) = 0
// (w = geo3.w, non-zero only in the uncentred form, where x_c = 0); cos^e's
// kink cos_l = 0 is a root of d_el v^2 + 2 d_c v - d_el (x_ref = 0 there).
fn kinks_v(j: Job) -> Kinks {
    var k: Kinks;
    k.n = 0;
    k.x = vec4f(3.0e38);
    let cs = profile_kinks(u32(j.geo1.w), j.prof);
    let d_el = j.geo1.y;
    let d_c = j.geo1.z;
    let cone = omc_form(j);
    // (loop_note: the exit test at the end; cs.x >= 1 for every kind with kinks)
    if (cs.x > 0.0) {
        var i = 0;
        loop {
            let c = select(cs.y, cs.z, i == 1);
            var r: vec3f;
            if (cone) {
                r = omc_roots(c, j);
            } else {
                r = quad_roots(d_el - c, 2.0 * d_c, -(d_el + c));
                r = vec3f(r.x, r.y - j.geo2.x, r.z - j.geo2.x);
            }
            for (var m = 0; m < i32(r.x); m++) {
                let y = select(r.y, r.z, m == 1);
                if (j.geo2.x + y > 0.0 && k.n < 4) {
                    k.x[k.n] = y;
                    k.n = k.n + 1;
                }
            }
            i = i + 1;
            if (i >= i32(cs.x)) {
                break;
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

// f / (1 + v^2), f = profile x phase, at v = x_ref + y on the v side, in one
// regime (1 / (1 + v^2) once: the phase's arguments and the kernel's factor)
fn g_value_v(y: f32, regime: u32, j: Job) -> f32 {
    let x = j.geo2.x + y;
    let inv = 1.0 / (1.0 + x * x);
    var f = phase_value(2.0 * x * x * inv, 2.0 * inv, j.phase);
    if (regime != REG_FULL) {
        f = f * profile_value(u32(j.geo1.w), profile_arg_v(y, inv, j), j.prof, regime);
    }
    return f * inv;
}

// Int over [y0 - r, y0 + r] of e^{-H (y - a)} f / (1 + v^2) dy, a = y0 - r,
// by Gauss-Legendre with the generated GLH node pairs (generated header),
// for the three channels' H at once (f and 1 / (1 + v^2) once per node).
// The kernel at the pair y0 +- r s: e^{-H r (1 +- s)} = e^{-H r} / X and
// e^{-H r} X, X = e^{H r s} (H r <= 1.25 on graded pieces: X <= 3.5), one
// exp per pair instead of two; each factor is within a few ulps, as the two
// exps were. (X's exponent is capped at 80 so that it stays finite: the cap
// is reached only by a piece the MAXP cap forced, which the error bound does
// not cover anyway, with H r s > 80; its minus-side weights come out below
// e^{-H r (1 - s)} there.)
fn piece_gauss(y0: f32, r: f32, regime: u32, j: Job, hs: vec3f) -> vec3f {
    var sum = vec3f(0.0);
    let e_r = exp(-hs * r);
    for (var k = 0; k < GLH; k++) {
        let s = GL_X[k];
        let gp = g_value_v(y0 + r * s, regime, j);
        let gm = g_value_v(y0 - r * s, regime, j);
        let x = exp(min(hs * (r * s), vec3f(80.0)));
        sum = sum + GL_W[k] * ((e_r / x) * gp + (e_r * x) * gm);
    }
    return r * sum;
}

// graded pieces of a kink-free interval [lo, hi] of the v side (offsets y)
// in one regime
fn integrate_v(lo: f32, hi: f32, regime: u32, j: Job, ch: Chan, sv: f32, wp: f32, count: ptr<function, i32>) -> vec3f {
    let big_h = j.geo0.z;
    let x_ref = j.geo2.x;
    var total = vec3f(0.0);
    var a = lo;
    // the exit test at the end of the body (loop_note in segment_entry.wgsl):
    // a test at the top ran one more masked Gauss piece per call on lavapipe
    if (a >= hi || *count >= MAXP) {
        return total;
    }
    loop {
        let xa = x_ref + a;
        let d = min(sqrt(xa * xa + sv * sv), sqrt(xa * xa + 1.0) / wp);
        // D = d / r >= (1 + KAPPA)/KAPPA and H r <= 1 (the Gauss rule's bound)
        let r0 = min(min(KAPPA * d / (1.0 + KAPPA), max(0.25, xa)), 1.0 / max(big_h, 1e-30));
        var b = a + 2.0 * r0;
        if (a + 2.5 * r0 >= hi || *count == MAXP - 1) {
            b = hi;
        }
        var r = 0.5 * (b - a);
        if (a == j.geo2.y && b == j.geo2.z && j.geo3.y >= 0.0) {
            // the whole segment in one piece: its length from the host (f64)
            r = 0.5 * j.geo3.y;
        }
        let y0 = a + r;
        total = total + exp(ch.ln_pre + ch.e_lo - ch.h * (a - j.geo2.y)) * piece_gauss(y0, r, regime, j, ch.h);
        *count = *count + 1;
        a = b;
        if (a >= hi || *count >= MAXP) {
            break;
        }
    }
    return total;
}

// The v-side pieces of [lo, hi] for a profile with knots in m = 1 - cos_l (a
// table, profile_table.wgsl): cos_l(v) = ((v^2 - 1) d_el + 2 d_c v)/(1 + v^2)
// has one extremum on v > 0 (d/dv: d_c v^2 - 2 d_el v - d_c = 0, roots of
// product -1), so m is monotone on [lo, y_e] and [y_e, hi], and the knots a
// monotone part crosses are the consecutive knots between m at its ends: each
// is crossed once, at the root of omc_roots inside the part (the nearer one,
// clamped into the part, so that f32 rounding cannot reorder the pieces).
// The walk keeps the gap (between knots g and g + 1) it is in, hence the
// piece's cubic; dark gaps are skipped. Cost: the knots crossed, plus one
// binary search per part.
fn integrate_knots(lo: f32, hi: f32, j: Job, ch: Chan, sv: f32, wp: f32, count: ptr<function, i32>) -> vec3f {
    let kind = u32(j.geo1.w);
    let n = i32(profile_nknots(kind, j.prof));
    let d_el = j.geo1.y;
    let d_c = j.geo1.z;
    var ye = hi;
    if (d_c != 0.0) {
        let s = sqrt(d_el * d_el + d_c * d_c);
        let q = d_el + select(-s, s, d_el >= 0.0);
        var ve = q / d_c;
        if (!(ve > 0.0)) {
            ve = -d_c / q;
        }
        ye = clamp(ve - j.geo2.x, lo, hi);
    }
    var total = vec3f(0.0);
    var x = lo;
    for (var part = 0; part < 2; part++) {
        let pb = select(hi, ye, part == 0);
        if (!(pb > x)) {
            continue;
        }
        let ma = profile_arg_at(false, x, j);
        let mb = profile_arg_at(false, pb, j);
        let down = mb < ma;
        let above = i32(profile_above(kind, j.prof, ma));
        var g = above - 1;
        var next = select(above - 1, above, down);
        loop {
            var xb = pb;
            var cross = false;
            if (next >= 0 && next < n) {
                let mk = profile_knot(kind, j.prof, u32(next));
                if ((down && mk > mb) || (!down && mk < mb)) {
                    let r = omc_roots(mk, j);
                    var dist = 3.0e38;
                    for (var m = 0; m < i32(r.x); m++) {
                        let y = select(r.y, r.z, m == 1);
                        let dd = max(max(x - y, y - pb), 0.0);
                        if (dd < dist) {
                            dist = dd;
                            xb = y;
                        }
                    }
                    xb = clamp(xb, x, pb);
                    cross = true;
                }
            }
            if (xb > x) {
                let reg = profile_gap(kind, j.prof, g);
                if (reg != REG_DARK) {
                    total = total + integrate_v(x, xb, reg, j, ch, sv, wp, count);
                }
            }
            x = xb;
            if (!cross) {
                break;
            }
            g = select(next - 1, next, down);
            next = select(next - 1, next + 1, down);
        }
        x = pb;
    }
    return total;
}

// Int_0^b of the nu-side integrand, expanded at nu = 0: the series of f
// once, the moments per channel (once when the channels agree: grey)
fn tail_piece(b: f32, regime: u32, j: Job, ch: Chan) -> vec3f {
    let c = f_series(true, 0.0, b, regime, j);
    var out = vec3f(0.0);
    // a run-time trip count (1 or 3): the shader compiler keeps one copy of
    // the moments instead of unrolling three (14 s more compilation on lavapipe)
    // (nch >= 1: the exit test at the end, segment_entry.wgsl's loop_note)
    let nch = chan_count(ch);
    var i = 0;
    loop {
        let big_h = ch.h[i];
        let m = moments_tail(b, big_h);
        let e = ch.ln_pre[i] + ch.e_lo[i] - big_h * (1.0 / b - j.geo0.x);
        out[i] = exp(e) * b * s_dot(c, m);
        i = i + 1;
        if (i >= nch) {
            break;
        }
    }
    return select(out, vec3f(out.x), nch == 1);
}

// one channel: the job's own (eval, tests)
fn airlight(j: Job) -> f32 {
    return airlight_rgb(j, chan_of(j)).x;
}

// the air-light of the job for the three channels of ch (the job's geo0.z:
// the largest H, which the planner grades for): the tail pieces, then the v
// pieces up to where the tail begins
fn airlight_rgb(j: Job, ch: Chan) -> vec3f {
    let tp = tail_plan(j);
    return max(airlight_body(j, ch, tp, tail_value(tp.n, tp.top, tp.nu_lo, tp.reg, j, ch)), vec3f(0.0));
}

// the tail of n ends: [0, top] (n = 1) or [0, top] minus [0, nu_lo] (n = 2),
// one copy of the tail's code in a loop (both copies would run on lavapipe,
// where a branch does not skip its code)
fn tail_value(n: i32, top: f32, nu_lo: f32, reg: u32, j: Job, ch: Chan) -> vec3f {
    var total = vec3f(0.0);
    if (n > 0) {
        // the exit test at the end (loop_note): a test at the top ran one
        // more masked tail piece, the largest code of the air-light
        var q = 0;
        loop {
            let tq = tail_piece(select(top, nu_lo, q == 1), reg, j, ch);
            total = total + select(tq, -tq, q == 1);
            q = q + 1;
            if (q >= n) {
                break;
            }
        }
    }
    return total;
}

// Where the far end v -> inf (t -> inf) is one tail piece [0, top] in nu =
// 1/v (step 3 of the plan above), and where the v pieces stop: the tail
// begins at v_t = 1/b_tail, b_tail <= min(1/2, KAPPA dist_nu(0)) and short of
// the profile's last kink (a table's last knot); it is used when the segment
// runs past 3 v_t. n = 0 when it is not used or its regime is dark (then
// y_end still stops the v pieces at 1/top). A tail shorter than 1e-30 in nu
// is not used: b_tail is that small only where the profile's last kink lies
// beyond v = 1e30 (cos^e with the axis perpendicular to the ray, whose kink
// cos_l = 0 recedes to v = inf), where 0.999 / v_kink rounds to 0 and the
// series at nu = 0 would divide by cos_l(0) = 0; what such a tail holds is
// below 1e-30 times the integrand's largest value, and the v pieces run to
// the job's end instead. Nor is it used for cos^e where cos_l(0) < cos_l(top)
// / 2: the tail's Taylor series at nu = 0 bounds its error relative to the
// largest |f| on its disc, which is no bound relative to the integral where
// f vanishes at nu = 0 to order e (a ray perpendicular to the axis: cos_l(0)
// = 0, every coefficient of cos^8 below nu^8 is 0, and the tail returned 0
// for a segment wholly inside it); the v pieces, whose nodes see f itself,
// run to the job's end, at most to y = V_END (1e18: v^2 stays finite in f32;
// what lies beyond is below 1e-36 times the largest f, and cos^e ~ v^-e
// there).
fn tail_plan(j: Job) -> TailPlan {
    return tail_plan_from(j, j.geo0.x);
}

// tail_plan for a tail that may begin no earlier than v_from >= v_lo (the
// start of the last lit piece of a shadowed segment's job,
// segment_entry.wgsl's window_airlight: the tail then lies inside that
// piece, as the piece's own job would put it; v_from = v_lo: tail_plan)
fn tail_plan_from(j: Job, v_from: f32) -> TailPlan {
    let v_lo = v_from;
    let unbounded = j.geo0.y < 0.0;
    let v_hi = j.geo0.y;
    let x_ref = j.geo2.x;
    let kind = u32(j.geo1.w);
    let sing = phase_sing(j.phase);
    let wp = profile_weight(kind, j.prof);
    let ks = kinks_v(j);
    var b_tail = min(0.5, KAPPA * min(sing.y, 1.0 / wp));
    if (ks.n > 0) {
        b_tail = min(b_tail, 0.999 / (x_ref + ks.x[ks.n - 1]));
    }
    if (kind == 1u) {
        // cos^e: within 2 KAPPA / e of the nearest zero of cos_l in nu, the
        // roots of (1 - nu^2) d_el + 2 d_c nu (real, of product -1; the
        // nearer one has |nu_0| = |d_el| / (|d_c| + sqrt(d_c^2 + d_el^2))).
        // Near it cos_l ~ c_0 (1 - nu / nu_0), and the Taylor coefficients of
        // (1 - nu / nu_0)^e are C(e, k) nu_0^-k: over [0, beta |nu_0|] the
        // series' NT-term truncation is about C(e, NT) beta^NT / (1 - beta)^e
        // relative to the integrand (beta = 2 KAPPA / e; e = 16, NT = 8:
        // 5e-8; e = 100: 6e-7). The weight sqrt(e) on the poles' distance
        // does not see the zero: a cos^16 tail over which cos_l grew by 36%
        // was 2% off, and one ending at a kink (beta = 0.999) answered 0
        let d_el = j.geo1.y;
        let d_c = j.geo1.z;
        let nu0 = abs(d_el) / (abs(d_c) + sqrt(d_c * d_c + d_el * d_el));
        b_tail = min(b_tail, 2.0 * KAPPA * nu0 / max(j.prof.x, 1.0));
    }
    // a table's knots: the tail [0, b] in nu stays short of the last one
    let nk = profile_nknots(kind, j.prof);
    for (var i = 0u; i < nk; i++) {
        let mk = profile_knot(kind, j.prof, i);
        if (mk > 0.0 && mk < 2.0) {
            let r = omc_roots(mk, j);
            for (var m = 0; m < i32(r.x); m++) {
                let v = x_ref + select(r.y, r.z, m == 1);
                if (v > 0.0) {
                    b_tail = min(b_tail, 0.999 / v);
                }
            }
        }
    }
    let v_t = 1.0 / b_tail;
    var tp: TailPlan;
    tp.n = 0;
    tp.top = 0.0;
    tp.nu_lo = 0.0;
    tp.reg = REG_DARK;
    tp.y_end = min(j.geo2.z, V_END);
    tp.count = 0;
    tp.ks = ks;
    tp.sv = sing.x;
    tp.wp = wp;
    if (unbounded || v_hi > 3.0 * v_t) {
        let top = min(b_tail, 1.0 / v_lo);
        let nu_lo = select(1.0 / v_hi, 0.0, unbounded);
        let vanishing = kind == 1u && !(profile_arg_at(true, 0.0, j) >= 0.5 * profile_arg_at(true, top, j));
        if (nu_lo * 3.0 <= top && top > 1e-30 && !vanishing) {
            let reg = profile_regime(kind, profile_arg_at(true, 0.5 * top, j), j.prof);
            if (reg != REG_DARK) {
                tp.n = select(1, 2, nu_lo > 0.0);
            }
            tp.top = top;
            tp.nu_lo = nu_lo;
            tp.reg = reg;
            tp.y_end = 1.0 / top - x_ref;
            tp.count = 1;
        }
    }
    return tp;
}

// start + the v pieces of the job from its start up to tp.y_end (tail_plan):
// per kink-free interval (a table's knots: integrate_knots) the graded Gauss
// pieces, dark intervals skipped
fn airlight_body(j: Job, ch: Chan, tp: TailPlan, start: vec3f) -> vec3f {
    let kind = u32(j.geo1.w);
    let sv = tp.sv;
    let wp = tp.wp;
    let ks = tp.ks;
    let nk = profile_nknots(kind, j.prof);
    var total = start;
    var count = tp.count;
    let y_end = tp.y_end;
    var a = j.geo2.y;
    if (nk > 0u) {
        if (y_end > a) {
            total = total + integrate_knots(a, y_end, j, ch, sv, wp, &count);
        }
        return total;
    }
    // (ks.n + 1 >= 1 intervals: the exit test at the end, loop_note)
    var i = 0;
    loop {
        var b = y_end;
        if (i < ks.n) {
            b = min(ks.x[i], y_end);
        }
        if (b > a) {
            let reg = profile_regime(kind, profile_arg_at(false, 0.5 * (a + b), j), j.prof);
            if (reg != REG_DARK) {
                total = total + integrate_v(a, b, reg, j, ch, sv, wp, &count);
            }
            a = b;
        }
        i = i + 1;
        if (i > ks.n) {
            break;
        }
    }
    return total;
}
