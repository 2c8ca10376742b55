// measurement tool (not a test): run one method over the reference lines (for callgrind / perf)
#[path = "../tests/common/mod.rs"]
mod common;
use airlight_core::{airlight, Method};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let m = match a[1].as_str() {
        "gl" => Method::GaussLegendre {
            nodes: a[2].parse().unwrap(),
        },
        "auto" => Method::Auto {
            tolerance: a[2].parse().unwrap(),
        },
        "adaptive" => Method::Adaptive {
            tolerance: a[2].parse().unwrap(),
            terms: a.get(3).map(|s| s.parse().unwrap()).unwrap_or(0),
        },
        other => Method::by_name(other).unwrap(),
    };
    let reps: usize = std::env::var("REPS").ok().and_then(|s| s.parse().ok()).unwrap_or(20);
    let cases = common::load_airlight();
    let mut s = 0.0;
    for _ in 0..reps {
        for c in &cases {
            s += airlight(&c.ray, &c.medium.channel(0), &c.light, &m).unwrap().value;
        }
    }
    println!("{s}");
}
