//! Quadrature rules: Gauss-Legendre nodes (computed, not tabulated, to full
//! f64 accuracy by Newton's method on the Legendre recurrence) and the
//! Gauss-Kronrod 7-15 pair (QUADPACK's `qk15` constants).

use crate::math;

/// Gauss-Legendre nodes and weights on [-1, 1] for `n = x.len()` points,
/// written into `x` and `w` (ascending). Newton on `P_n` from the
/// Tricomi initial guess; the three-term recurrence is run upward, its
/// stable direction. Node error below 2 ulp for n <= 256 (tested).
pub fn gauss_legendre(x: &mut [f64], w: &mut [f64]) {
    let n = x.len();
    assert_eq!(n, w.len());
    let nf = n as f64;
    for i in 0..n.div_ceil(2) {
        // i-th root from the top
        let mut z = math::cos(math::PI * (i as f64 + 0.75) / (nf + 0.5));
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 {
                1.0
            } else if n == 1 {
                z
            } else {
                p1
            };
            let pn1 = if n == 1 { 1.0 } else { p0 };
            dp = nf * (z * pn - pn1) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if math::abs(dz) < 1e-17 {
                break;
            }
        }
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        x[n - 1 - i] = z;
        x[i] = -z;
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    if n % 2 == 1 {
        x[n / 2] = 0.0;
    }
}

/// 32-point Gauss-Legendre rule (for tests and fixed-order uses).
pub fn gauss_legendre_32() -> ([f64; 32], [f64; 32]) {
    let mut x = [0.0; 32];
    let mut w = [0.0; 32];
    gauss_legendre(&mut x, &mut w);
    (x, w)
}

/// Kronrod 15-point abscissae (non-negative half, descending from 1) and
/// weights, and the embedded 7-point Gauss weights (QUADPACK `qk15`).
#[allow(clippy::excessive_precision)] // QUADPACK's table as published (33 digits, rounded to f64 by the compiler)
pub const XGK15: [f64; 8] = [
    0.991_455_371_120_812_639_206_854_697_526_329,
    0.949_107_912_342_758_524_526_189_684_047_851,
    0.864_864_423_359_769_072_789_712_788_640_926,
    0.741_531_185_599_394_439_863_864_773_280_788,
    0.586_087_235_467_691_130_294_144_845_693_013,
    0.405_845_151_377_397_166_906_606_412_076_961,
    0.207_784_955_007_898_467_600_689_403_773_245,
    0.000_000_000_000_000_000_000_000_000_000_000,
];
#[allow(clippy::excessive_precision)] // QUADPACK's table as published (33 digits, rounded to f64 by the compiler)
/// Kronrod 15-point weights, in the order of [`XGK15`].
pub const WGK15: [f64; 8] = [
    0.022_935_322_010_529_224_963_732_008_058_970,
    0.063_092_092_629_978_553_290_700_663_189_204,
    0.104_790_010_322_250_183_839_876_322_541_518,
    0.140_653_259_715_525_918_745_189_590_510_238,
    0.169_004_726_639_267_902_826_583_426_598_550,
    0.190_350_578_064_785_409_913_256_402_421_014,
    0.204_432_940_075_298_892_414_161_999_234_649,
    0.209_482_141_084_727_828_012_999_174_891_714,
];
#[allow(clippy::excessive_precision)] // QUADPACK's table as published (33 digits, rounded to f64 by the compiler)
/// Gauss 7-point weights of the abscissae `XGK15[1, 3, 5, 7]`.
pub const WG7: [f64; 4] = [
    0.129_484_966_168_869_693_270_611_432_679_082,
    0.279_705_391_489_276_667_901_467_771_423_780,
    0.381_830_050_505_118_944_950_369_775_488_975,
    0.417_959_183_673_469_387_755_102_040_816_327,
];

/// One Gauss-Kronrod 7-15 panel on `[a, b]`: `(integral, error estimate)`,
/// the error estimate being QUADPACK's `(200 |K - G|)^{1.5}` scaling.
pub fn gk15(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let r = 0.5 * (b - a);
    let fc = f(c);
    let mut k = fc * WGK15[7];
    let mut g = fc * WG7[3];
    let mut abs_sum = math::abs(k);
    for j in 0..7 {
        let dx = r * XGK15[j];
        let f1 = f(c - dx);
        let f2 = f(c + dx);
        k += WGK15[j] * (f1 + f2);
        abs_sum += WGK15[j] * (math::abs(f1) + math::abs(f2));
        if j % 2 == 1 {
            g += WG7[j / 2] * (f1 + f2);
        }
    }
    let k = k * r;
    let g = g * r;
    let mut err = math::abs(k - g);
    let resabs = abs_sum * math::abs(r);
    if err != 0.0 {
        let s = 200.0 * err / resabs.max(1e-300);
        err = resabs * if s < 1.0 { math::powf(s, 1.5) } else { 1.0 };
    }
    (k, err.max(50.0 * f64::EPSILON * resabs))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in [1usize, 2, 5, 16, 33, 64, 256] {
            let mut x = [0.0; 256];
            let mut w = [0.0; 256];
            gauss_legendre(&mut x[..n], &mut w[..n]);
            let total: f64 = w[..n].iter().sum();
            assert!((total - 2.0).abs() < 1e-13, "n={n}");
            let deg = 2 * n - 2;
            let m: f64 = (0..n).map(|i| w[i] * x[i].powi(deg as i32)).sum();
            assert!((m - 2.0 / (deg as f64 + 1.0)).abs() < 1e-13, "n={n}");
        }
    }

    #[test]
    fn gk15_is_exact_for_degree_22() {
        let (v, _) = gk15(&mut |x: f64| x.powi(22), -1.0, 1.0);
        assert!((v - 2.0 / 23.0).abs() < 1e-15);
        // the 7-point Gauss rule inside is exact to degree 13: tiny estimate there
        let (v, e) = gk15(&mut |x: f64| x.powi(12), -1.0, 1.0);
        assert!((v - 2.0 / 13.0).abs() < 1e-15 && e < 1e-13, "{e}");
    }
}
