//! The renderer's air-light with `auto` at tolerance 1e-4 against the
//! reference quadrature, pixel by pixel (48x27, every light type, an RGB
//! medium, surfaces that end the camera rays at many distances).
//!
//! | quantity | bound | why |
//! |---|---|---|
//! | relative difference per pixel and channel | 1e-4 on >= 99% of pixels | the tolerance asked for |
//! | relative difference, all pixels | 1e-2 | a miss on a few pixels is allowed, a wrong branch is not |
//! | surface term | identical | it does not depend on the method |

use airlight_core::Method;
use airlight_tests::stage;

#[test]
fn auto_airlight_matches_reference_per_pixel() {
    let (w, h) = (48, 27);
    let auto = stage(w, h, Method::Auto { tolerance: 1e-4 });
    let reference = stage(w, h, Method::Reference);
    let (mut ok, mut total, mut worst) = (0usize, 0usize, 0.0f64);
    let mut peak = 0.0f64;
    let mut pairs = Vec::new();
    for j in 0..h {
        for i in 0..w {
            let a = auto.pixel(i, j).unwrap();
            let r = reference.pixel(i, j).unwrap();
            assert_eq!(a.surface, r.surface, "pixel ({i}, {j})");
            pairs.push((a.airlight, r.airlight));
            peak = peak.max(r.airlight.iter().cloned().fold(0.0, f64::max));
        }
    }
    assert!(peak > 0.0);
    for (a, r) in pairs {
        // Channels below 1e-12 of the image's peak are invisible: absolute there.
        let rel = (0..3)
            .map(|c| (a[c] - r[c]).abs() / r[c].max(1e-12 * peak))
            .fold(0.0, f64::max);
        total += 1;
        if rel <= 1e-4 {
            ok += 1;
        }
        worst = worst.max(rel);
    }
    let frac = ok as f64 / total as f64;
    assert!(
        frac >= 0.99,
        "only {:.2}% of pixels within 1e-4 (worst {worst:e})",
        100.0 * frac
    );
    assert!(worst <= 1e-2, "worst pixel {worst:e}");
}
