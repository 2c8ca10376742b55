// table: a tabulated (IES) profile, airlight-core's `Table` (light.rs): the
// Fritsch-Carlson monotone cubic Hermite interpolant in c = cos_l, here in
// m = 1 - cos_l (the cone's cancellation-free argument):
//   I(m) = y_i + s_i t + A_i t^2 + B_i t^3,  t = c - c_i = m_i - m,  m in [m_{i+1}, m_i],
// knots i = 0 .. n-1 in increasing c (decreasing m_i = 1 - c_i, from the host
// in f64), A_i, B_i formed on the host in f64 (light.rs's formula) and
// rounded to f32. Outside [c_0, c_{n-1}] the profile is 0, except that a
// table reaching 180 degrees (c_0 = -1) or starting at 0 (c_{n-1} = 1)
// covers its end (the core's open ends). The records come from the function
// table_data (the frame path: the scene buffer, intersect.wgsl; eval: its own
// binding, table_eval.wgsl), at a base the light's profile parameters give:
//   [base]          = (n, open_lo, open_hi, 0)
//   [base + 1 + 2i] = (m_i, y_i, s_i, A_i)
//   [base + 2 + 2i] = (B_i, dark_i (1: y_i = y_{i+1} = s_i = s_{i+1} = 0), 0, 0)
// Error of the f32 value: the Fritsch-Carlson slopes have |s_i|, |s_{i+1}|
// <= 3 |d_i| (d_i = (y_{i+1} - y_i)/h_i, h_i = c_{i+1} - c_i), so on the
// interval (0 <= t <= h_i) |s_i t| <= 3 Y, |A_i t^2| <= 12 Y, |B_i t^3| <= 8 Y,
// Y = max(y_i, y_{i+1}) >= |d_i| h_i: Horner's three multiply-adds in f32
// err by <= 6 u (1 + 3 + 12 + 8) Y = 144 u Y and the f32 coefficients by
// <= 24 u Y (u = 2^-24): <= 1.0e-5 Y in all, relative to the interval's
// larger knot value (a worst case; the terms rarely all peak together). An
// error dm in m adds |I'| dm <= 3 Y dm / h_i.

fn tab_n(base: u32) -> u32 {
    return u32(table_data(base).x);
}

fn tab_knot(base: u32, i: u32) -> vec4f {
    return table_data(base + 1u + 2u * i);
}

fn tab_coef(base: u32, i: u32) -> vec4f {
    return table_data(base + 2u + 2u * i);
}

// the cubic of interval i at m = 1 - cos_l
fn tab_cubic(base: u32, i: u32, m: f32) -> f32 {
    let k = tab_knot(base, i);
    let b = tab_coef(base, i).x;
    let t = k.x - m;
    return ((b * t + k.w) * t + k.z) * t + k.y;
}

// the number of knots with m_k > m (m_k decreasing in k): binary search
fn tab_above(base: u32, m: f32) -> u32 {
    var lo = 0u;
    var hi = tab_n(base);
    while (lo < hi) {
        let mid = (lo + hi) / 2u;
        if (tab_knot(base, mid).x > m) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    return lo;
}

// the interval of gap g (g: between knots g and g + 1; -1 below c_0, n - 1
// above c_{n-1}), -1 where the profile is 0 there
fn tab_gap_interval(base: u32, g: i32) -> i32 {
    let hd = table_data(base);
    let n = i32(hd.x);
    var i = g;
    if (g < 0) {
        if (hd.y < 0.5) {
            return -1;
        }
        i = 0;
    }
    if (g >= n - 1) {
        if (hd.z < 0.5) {
            return -1;
        }
        i = n - 2;
    }
    if (tab_coef(base, u32(i)).y > 0.5) {
        return -1;
    }
    return i;
}

// the interval at m as light.rs's Table::interval chooses it (the largest
// i <= n - 2 with c_i <= c), -1 where dark
fn tab_interval(base: u32, m: f32) -> i32 {
    let n = tab_n(base);
    if (!(m <= tab_knot(base, 0u).x)) {
        return tab_gap_interval(base, -1);
    }
    if (m < tab_knot(base, n - 1u).x) {
        return tab_gap_interval(base, i32(n) - 1);
    }
    // knots with m_k >= m, minus 1, at most n - 2
    var lo = 0u;
    var hi = n;
    while (lo < hi) {
        let mid = (lo + hi) / 2u;
        if (tab_knot(base, mid).x >= m) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    return tab_gap_interval(base, min(i32(lo) - 1, i32(n) - 2));
}

// the profile at m = 1 - cos_l (surface shading)
fn tab_at(base: u32, m: f32) -> f32 {
    let i = tab_interval(base, m);
    if (i < 0) {
        return 0.0;
    }
    return max(tab_cubic(base, u32(i), m), 0.0);
}
