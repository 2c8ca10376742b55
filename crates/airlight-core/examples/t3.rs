use airlight_core::*;
fn main() {
    let m = Medium::new(1e-6, 1e-6, Phase::CornetteShanks { g: 0.0 }).unwrap();
    let cases = [
        ([1.0, 0.0, 0.0], [-1.4165998671383914e-5, 100.0, 0.0], [9.4244397270789e-7, 0.9999999999995559, -0.0]),
        ([0.20098418133773, 0.9795944869444716, 0.0], [97.95944584730552, -20.098432010707224, 0.0], [0.9795946763603669, -0.20098325812472104, 0.0]),
    ];
    for (d, p, a) in cases {
        let ray = Ray::new([0.0; 3], d, 0.0, f64::INFINITY).unwrap();
        let l = Light::spot(p, a, Profile::cos_power(1.0).unwrap()).unwrap();
        if let Ok(frame::Geometry::Frame(f)) = frame::Geometry::new(&ray, &m, &l) { println!("x_h {:e} h {:e} d_el {:e} d_c {:e} d_out {:e} halves {:?} {:?}", f.x_h, f.h, f.d_el, f.d_c, f.d_out, f.v_half, f.nu_half); }
        for meth in [Method::Reference, Method::Auto { tolerance: 1e-9 }, Method::Auto { tolerance: 1e-12 }, Method::GaussLegendre { nodes: 256 }] {
            let e = airlight(&ray, &m, &l, &meth).unwrap();
            println!("  {:>14}: {:.15e} work {} err {:.1e}", e.method, e.value, e.work, e.error_estimate);
        }
    }
}
