// measurement tool (not a test): work per reference line
#[path = "../tests/common/mod.rs"]
mod common;
use airlight_core::{airlight, frame::Geometry, Method};
fn main() {
    let tol: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(1e-6);
    for c in common::load_airlight() {
        let m = c.medium.channel(0);
        let e = airlight(&c.ray, &m, &c.light, &Method::Auto { tolerance: tol }).unwrap();
        let (h, kind) = match Geometry::new(&c.ray, &m, &c.light).unwrap() {
            Geometry::Frame(f) => (f.big_h, format!("{:?} {:?}", f.phase.name(), f.profile.name())),
            _ => (0.0, String::new()),
        };
        println!(
            "{:>3} {:>9} H={:9.2e} work {:>3} err {:.1e} {}",
            c.line,
            c.category,
            h,
            e.work,
            common::rel_err(e.value * c.intensity[0], c.reference),
            kind
        );
    }
}
