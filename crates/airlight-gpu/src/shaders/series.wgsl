// series: truncated Taylor series in f32, NT coefficients (NT is a generated
// const). S holds c_0 .. c_{NT-1} of f(x0 + e) = sum c_k e^k + O(e^NT).
// Products are truncated Cauchy products; reciprocal and power use the
// recurrences from differentiating q b = 1 and a y' = p a' y (Knuth, TAOCP
// vol. 2, 4.7), each O(NT^2) and dividing only by c_0. The same algebra as
// airlight-core's `series.rs`, in f32.

alias S = array<f32, NT>;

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

fn s_add(a: S, b: S) -> S {
    var r = a;
    var bb = b;
    for (var i = 0; i < NT; i++) {
        r[i] = r[i] + bb[i];
    }
    return r;
}

fn s_scale(a: S, c: f32) -> S {
    var r = a;
    for (var i = 0; i < NT; i++) {
        r[i] = r[i] * c;
    }
    return r;
}

// c a + d
fn s_affine(a: S, c: f32, d: f32) -> S {
    var r = s_scale(a, c);
    r[0] = r[0] + d;
    return r;
}

fn s_mul(a: S, b: S) -> S {
    var aa = a;
    var bb = b;
    var r: S;
    for (var n = 0; n < NT; n++) {
        var acc = 0.0;
        for (var k = 0; k <= n; k++) {
            acc = acc + aa[k] * bb[n - k];
        }
        r[n] = acc;
    }
    return r;
}

fn s_recip(a: S) -> S {
    var aa = a;
    var q: S;
    let inv = 1.0 / aa[0];
    q[0] = inv;
    for (var n = 1; n < NT; n++) {
        var acc = 0.0;
        for (var k = 1; k <= n; k++) {
            acc = acc + aa[k] * q[n - k];
        }
        q[n] = -acc * inv;
    }
    return q;
}

// a^p for a_0 > 0: y_n = (1/(n a_0)) sum_{k=1}^{n} (p k - (n - k)) a_k y_{n-k}
fn s_pow(a: S, p: f32) -> S {
    var aa = a;
    var y: S;
    y[0] = pow(aa[0], p);
    let inv = 1.0 / aa[0];
    for (var n = 1; n < NT; n++) {
        var acc = 0.0;
        for (var k = 1; k <= n; k++) {
            acc = acc + (p * f32(k) - f32(n - k)) * aa[k] * y[n - k];
        }
        y[n] = acc * inv / f32(n);
    }
    return y;
}

fn s_dot(a: S, b: array<f32, NT>) -> f32 {
    var aa = a;
    var bb = b;
    var acc = 0.0;
    for (var i = 0; i < NT; i++) {
        acc = acc + aa[i] * bb[i];
    }
    return acc;
}
