// mathf: f32 elementary functions whose accuracy WGSL does not promise.
//
// WGSL bounds sin/cos only to 2^-11 absolute on [-pi, pi] and atan2 to 4096
// ulp; the exponential integrals below need a few ulp at arguments up to
// 1e4, so sine, cosine and arctangent are computed here (Cephes `sinf.c`,
// `cosf.c`, `atanf.c`, S. L. Moshier: Cody-Waite reduction by pi/4 in three
// parts, then degree-7/8 polynomials; peak error about 2 ulp for |x| < 8192).
// exp and log are the builtins (WGSL: 3 + 2|x| ulp and 3 ulp / 2^-21
// absolute), whose error is of the order of the rounding of their argument.
// `expm1` for small arguments by its Taylor series (|x| < 1e-2: 5 terms,
// error below 1e-12 relative).

const PI_F: f32 = 3.14159265358979323846;
const FRAC_1_4PI_F: f32 = 0.0795774715459476679;
const EULER_F: f32 = 0.577215664901532860607;

const CW_DP1: f32 = 0.78515625;
const CW_DP2: f32 = 2.4187564849853515625e-4;
const CW_DP3: f32 = 3.77489497744594108e-8;
const FOUR_OVER_PI: f32 = 1.27323954473516;

fn sin_poly(z: f32) -> f32 {
    let zz = z * z;
    return ((-1.9515295891e-4 * zz + 8.3321608736e-3) * zz - 1.6666654611e-1) * zz * z + z;
}

fn cos_poly(z: f32) -> f32 {
    let zz = z * z;
    return ((2.443315711809948e-5 * zz - 1.388731625493765e-3) * zz + 4.166664568298827e-2) * zz * zz
        - 0.5 * zz + 1.0;
}

// (sin x, cos x)
fn sincos_f(x: f32) -> vec2f {
    let ax = abs(x);
    var j = u32(ax * FOUR_OVER_PI);
    j = j + (j & 1u);
    let y = f32(j);
    let z = ((ax - y * CW_DP1) - y * CW_DP2) - y * CW_DP3;
    j = j & 7u;
    var ssign = select(1.0, -1.0, x < 0.0);
    var csign = 1.0;
    if (j > 3u) {
        j = j - 4u;
        ssign = -ssign;
        csign = -csign;
    }
    if (j > 1u) {
        csign = -csign;
    }
    let sp = sin_poly(z);
    let cp = cos_poly(z);
    var s: f32;
    var c: f32;
    if (j == 1u || j == 2u) {
        s = cp;
        c = sp;
    } else {
        s = sp;
        c = cp;
    }
    return vec2f(ssign * s, csign * c);
}

fn atan_f(x: f32) -> f32 {
    let ax = abs(x);
    var y0 = 0.0;
    var t = ax;
    if (ax > 2.414213562373095) {
        y0 = 1.5707963267948966;
        t = -1.0 / ax;
    } else if (ax > 0.4142135623730950) {
        y0 = 0.7853981633974483;
        t = (ax - 1.0) / (ax + 1.0);
    }
    let z = t * t;
    let y = (((8.05374449538e-2 * z - 1.38776856032e-1) * z + 1.99777106478e-1) * z - 3.33329491539e-1) * z * t + t;
    return select(y0 + y, -(y0 + y), x < 0.0);
}

fn atan2_f(y: f32, x: f32) -> f32 {
    if (x == 0.0) {
        if (y == 0.0) {
            return 0.0;
        }
        return select(1.5707963267948966, -1.5707963267948966, y < 0.0);
    }
    let a = atan_f(y / x);
    if (x > 0.0) {
        return a;
    }
    // x < 0: the sign of y picks the side of the cut (y = -0 is the lower side)
    return select(a + PI_F, a - PI_F, y < 0.0 || (y == 0.0 && (bitcast<u32>(y) >> 31u) == 1u));
}

// e^x - 1 without cancellation for small |x|.
fn expm1_f(x: f32) -> f32 {
    if (abs(x) < 1e-2) {
        return x * (1.0 + x * (0.5 + x * (1.0 / 6.0 + x * (1.0 / 24.0 + x * (1.0 / 120.0)))));
    }
    return exp(x) - 1.0;
}
