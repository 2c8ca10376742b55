//! Per query of a category: auto's work and time against gauss_legendre's
//! (issue 10: auto off the front in point-far / point-near at 1e-2, 1e-3).
//!
//! `cargo run --release -p airlight-bench --example point_cost -- point-far 1e-3 32`

use std::hint::black_box;

use airlight_bench::queries;
use airlight_bench::sweep::{rel_err, time_ns, Settings};
use airlight_core::{airlight, Method};

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "point-far".into());
    let tol: f64 = args.next().map(|s| s.parse().unwrap()).unwrap_or(1e-3);
    let nodes: usize = args.next().map(|s| s.parse().unwrap()).unwrap_or(32);
    let s = Settings {
        batch_ns: 5e4,
        batches: 3,
    };
    let cats = queries::categories(100, 20240605);
    let c = cats.iter().find(|c| c.name == name).expect("no such category");
    let (ma, mg) = (Method::Auto { tolerance: tol }, Method::GaussLegendre { nodes });
    let (mut ta, mut tg) = (vec![], vec![]);
    for q in &c.queries {
        let a = airlight(&q.ray, &q.medium, &q.light, &ma).unwrap();
        let g = airlight(&q.ray, &q.medium, &q.light, &mg).unwrap();
        let t = |m: &Method| {
            time_ns(&s, || {
                let _ = black_box(airlight(
                    black_box(&q.ray),
                    black_box(&q.medium),
                    black_box(&q.light),
                    m,
                ));
            })
        };
        let (t_a, t_g) = (t(&ma), t(&mg));
        ta.push(t_a);
        tg.push(t_g);
        println!(
            "{} {:<40} H {:9.3e} auto {:>11} pieces {:3} evals {:4} err {:8.1e} {:6.0} ns | gl{nodes} err {:8.1e} {:6.0} ns",
            if q.ray.t_max().is_finite() { "fin" } else { "inf" },
            format!("{:?}", q.medium.phase()),
            q.big_h,
            a.method.name(),
            a.work.pieces,
            a.work.evaluations,
            rel_err(a.value, q.reference),
            t_a,
            rel_err(g.value, q.reference),
            t_g
        );
    }
    let med = |v: &mut Vec<f64>| airlight_bench::sweep::median(v);
    println!("median auto {:.0} ns, gl{nodes} {:.0} ns", med(&mut ta), med(&mut tg));
}
