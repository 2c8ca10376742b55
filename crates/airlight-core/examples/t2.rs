use airlight_core::*;
fn main() {
    let ray = |tmin: f64, tmax: f64| Ray::new([0.0; 3], [1.0, 0.0, 0.0], tmin, tmax).unwrap();
    let m = Medium::new(1e-6, 1e-6, Phase::DoubleHg { g1: -0.6512049204784102, g2: -0.999, weight: 0.45449360807072214 }).unwrap();
    let l = Light::point([0.9765897945072399, 1.0000000000000002e-12, 0.0]).unwrap();
    let xh = 0.9765897945072399;
    let r = |a: f64, b: f64, meth: Method| airlight(&ray(a, b), &m, &l, &meth).unwrap();
    for (a, b) in [(xh + 1e-9, f64::INFINITY), (xh + 1e-9, 1e3), (xh + 1e-9, xh + 1e-6), (xh + 1e-6, f64::INFINITY), (1.0, f64::INFINITY), (10.0, f64::INFINITY)] {
        let e1 = r(a, b, Method::Reference);
        let e2 = r(a, b, Method::Auto { tolerance: 1e-11 });
        println!("[{a:.10}, {b:e}] ref {:.12e} ({} {:.1e}) auto {:.12e} rel {:.1e}", e1.value, e1.work, e1.error_estimate, e2.value, (e1.value - e2.value).abs() / e2.value);
    }
}
