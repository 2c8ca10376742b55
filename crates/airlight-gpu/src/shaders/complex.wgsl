// complex: f32 complex arithmetic on vec2f (re, im).
// Division by Smith's algorithm (no overflow of |b|^2); exp and log through
// the accurate sincos_f / atan2_f of mathf.

fn c_mul(a: vec2f, b: vec2f) -> vec2f {
    return vec2f(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x);
}

fn c_div(a: vec2f, b: vec2f) -> vec2f {
    if (abs(b.x) >= abs(b.y)) {
        let r = b.y / b.x;
        let d = b.x + b.y * r;
        return vec2f((a.x + a.y * r) / d, (a.y - a.x * r) / d);
    }
    let r = b.x / b.y;
    let d = b.x * r + b.y;
    return vec2f((a.x * r + a.y) / d, (a.y * r - a.x) / d);
}

fn c_recip(b: vec2f) -> vec2f {
    return c_div(vec2f(1.0, 0.0), b);
}

fn c_abs(a: vec2f) -> f32 {
    let m = max(abs(a.x), abs(a.y));
    if (m == 0.0) {
        return 0.0;
    }
    let p = a / m;
    return m * sqrt(dot(p, p));
}

// e^{i y}
fn c_cis(y: f32) -> vec2f {
    let sc = sincos_f(y);
    return vec2f(sc.y, sc.x);
}

fn c_exp(a: vec2f) -> vec2f {
    return exp(a.x) * c_cis(a.y);
}

// principal log, arg in (-pi, pi], the sign of a zero imaginary part kept
fn c_log(a: vec2f) -> vec2f {
    return vec2f(log(c_abs(a)), atan2_f(a.y, a.x));
}
