#[path = "../tests/common/mod.rs"]
mod common;
use airlight_core::{airlight, Method};
fn main() {
    let cases = common::load_airlight();
    let m = Method::Adaptive { tolerance: 1e-3, terms: 12 };
    let mut s = 0.0;
    for _ in 0..20 { for c in &cases { s += airlight(&c.ray, &c.medium.channel(0), &c.light, &m).unwrap().value; } }
    println!("{s}");
}
