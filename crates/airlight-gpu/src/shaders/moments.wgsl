// moments: the kernel's moments in the basis a Taylor piece needs, computed
// in the direction in which each recurrence is stable (math-notes, "Moments in
// a shifted basis": the upward recurrence loses everything in f32).
//
// v piece [a, b], x0 = (a+b)/2, r = (b-a)/2, s = (x - x0)/r:
//   J_k = Int e^{-H x} s^k / (1 + x^2) dx  =  r e^{-H a} Jh_k
//   (1 + x0^2) Jh_k + 2 x0 r Jh_{k+1} + r^2 Jh_{k+2} = Q_k(H r)      (from 1 + x^2 in s)
//   Q_k(al) = Int_{-1}^{1} e^{-al (1+s)} s^k ds,  al Q_k = (-1)^k - e^{-2 al} + k Q_{k-1}.
// Jh: its homogeneous solutions grow like (sqrt(1 + x0^2)/r)^k upward, so it
// is run downward from zeros at MJ = NT + 24 (the planner keeps
// r/sqrt(1 + x0^2) <= 1/2: error 2^-24 at k < NT). Q: upward is stable for
// k <= al, downward for k > al (error factor al/k per step), started from 0
// at MJ + 32.
//
// tail piece [0, b] in nu = 1/v, expanded at nu = 0 in t = nu/b:
//   T_j = Int_0^b e^{-H/nu} t^j / (1 + nu^2) dnu  =  b e^{-H/b} Th_j
//   Th_j + b^2 Th_{j+2} = S_{j+2}(H/b),  S_n = e^x E_n(x)  (Int_0^b e^{-H/x} x^j dx = b^{j+1} E_{j+2}(H/b))
// run downward (error factor b^2 <= 1/4 per two steps).

fn moments_q(alpha: f32) -> array<f32, MJ> {
    var q: array<f32, MJ>;
    let e2 = exp(-2.0 * alpha);
    let em = expm1_f(-2.0 * alpha);
    var kup = -1;
    if (alpha >= 1.0) {
        q[0] = -em / alpha;
        kup = min(i32(floor(alpha)), MJ - 1);
        for (var k = 1; k <= kup; k++) {
            let odd = (k & 1) == 1;
            let num = select(-em, -1.0 - e2, odd);
            q[k] = (num + f32(k) * q[k - 1]) / alpha;
        }
    }
    if (kup < MJ - 1) {
        var qk = 0.0;
        for (var k = MJ + 32; k > kup + 1; k--) {
            // Q_{k-1} = (al Q_k - (-1)^k + e^{-2 al}) / k
            let odd = (k & 1) == 1;
            let num = select(alpha * qk + em, alpha * qk + 1.0 + e2, odd);
            qk = num / f32(k);
            if (k - 1 < MJ) {
                q[k - 1] = qk;
            }
        }
    }
    return q;
}

fn moments_v(x0: f32, r: f32, big_h: f32) -> array<f32, NT> {
    var q = moments_q(big_h * r);
    var out: array<f32, NT>;
    let c0 = 1.0 + x0 * x0;
    let c1 = 2.0 * x0 * r;
    let c2 = r * r;
    var j1 = 0.0;
    var j2 = 0.0;
    for (var k = MJ - 1; k >= 0; k--) {
        let j = (q[k] - c2 * j2 - c1 * j1) / c0;
        if (k < NT) {
            out[k] = j;
        }
        j2 = j1;
        j1 = j;
    }
    return out;
}

// out[n] = S_n(x) = e^x E_n(x), 1 <= n <= MJ + 1, x >= 0.
fn en_scaled(x: f32) -> array<f32, MJ2> {
    var s: array<f32, MJ2>;
    if (x < 1e-30) {
        s[1] = 3.0e38;
        for (var n = 2; n < MJ2; n++) {
            s[n] = 1.0 / f32(n - 1);
        }
        return s;
    }
    var nstar = 1;
    if (x <= 1.0) {
        s[1] = exp(x) * e1_as_5_1_53(x);
    } else {
        nstar = clamp(i32(round(x)), 1, MJ2 - 1);
        if (nstar == 1) {
            s[1] = e1s_as_5_1_56(x);
        } else {
            s[nstar] = ens_cf(f32(nstar), x);
        }
        for (var n = nstar - 1; n >= 1; n--) {
            s[n] = (1.0 - f32(n) * s[n + 1]) / x;
        }
    }
    for (var n = nstar; n < MJ2 - 1; n++) {
        s[n + 1] = (1.0 - x * s[n]) / f32(n);
    }
    return s;
}

fn moments_tail(b: f32, big_h: f32) -> array<f32, NT> {
    var s = en_scaled(big_h / b);
    var out: array<f32, NT>;
    let b2 = b * b;
    var t1 = 0.0;
    var t2 = 0.0;
    for (var j = MJ - 1; j >= 0; j--) {
        let t = s[j + 2] - b2 * t2;
        if (j < NT) {
            out[j] = t;
        }
        t2 = t1;
        t1 = t;
    }
    return out;
}
