// measurement tool (not a test): evaluate one line of the reference data with several methods
#[path = "../tests/common/mod.rs"]
mod common;
use airlight_core::{airlight, Method};
fn main() {
    let line: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let cases = common::load_airlight();
    let c = cases.iter().find(|c| c.line == line).unwrap();
    if let Ok(airlight_core::frame::Geometry::Frame(f)) =
        airlight_core::frame::Geometry::new(&c.ray, &c.medium.channel(0), &c.light)
    {
        println!(
            "x_h {:.20e} h {:.20e} H {:.3e} d_el {} d_c {}",
            f.x_h, f.h, f.big_h, f.d_el, f.d_c
        );
    }
    for m in std::env::args().skip(2) {
        let method: Method = match m.as_str() {
            s if s.starts_with("dual") => Method::Dual {
                terms: s[4..].parse().unwrap_or(8),
                expansion: airlight_core::Expansion::Midpoint,
            },
            s if s.starts_with("first") => Method::First {
                terms: s[5..].parse().unwrap_or(8),
                expansion: airlight_core::Expansion::Midpoint,
            },
            s if s.starts_with("adaptive") => Method::Adaptive {
                tolerance: s[8..].parse().unwrap_or(1e-6),
                terms: 0,
            },
            s if s.starts_with("gl") => Method::GaussLegendre {
                nodes: s[2..].parse().unwrap(),
            },
            s => Method::by_name(s).unwrap(),
        };
        let e = airlight(&c.ray, &c.medium.channel(0), &c.light, &method).unwrap();
        let v = e.value * c.intensity[0];
        println!(
            "{m:>12}: {v:.16e} ref {:.16e} rel {:.2e} work {} err {:.2e}",
            c.reference,
            common::rel_err(v, c.reference),
            e.work,
            e.error_estimate * c.intensity[0]
        );
    }
}
#[allow(dead_code)]
fn _unused() {}
