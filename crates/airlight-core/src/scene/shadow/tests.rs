//! The interval code against brute force: dense shadow rays along each
//! segment, cast with the scene's own `occluded` (the surface shadow rays of
//! the renderer), for every occluder kind and the cases that stress it
//! (grazing lines, segments that start in the shadow or pass through the
//! occluder, lights inside, on and outside the object).
//!
//! A sample may disagree with the intervals only where it lies within
//! `DELTA (1 + |o - l| + |t|)` of a computed interval end, or where brute
//! force itself flips within that distance of the sample (a boundary that
//! the line grazes or runs inside). Each test prints its tally (run with
//! `--nocapture`): samples, disagreements near an end, near a boundary, and
//! the largest distance of a disagreement from the nearest end.

use alloc::vec::Vec;
use std::println;

use super::*;
use crate::eval::{airlight, airlight_rgb, Method};
use crate::light::{Light, Profile};
use crate::medium::{Medium, MediumRgb, Ray};
use crate::phase::Phase;
use crate::scene::bvh::{Bvh, Triangle};
use crate::scene::{box_triangles, Camera, Object, RenderSettings, Scene, Shape};

/// Relative distance from an end within which a disagreement is rounding.
const DELTA: f64 = 1e-8;
/// Samples per segment.
const SAMPLES: usize = 2000;

struct Rng(u64);
impl Rng {
    fn f(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn u(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.f()
    }
    fn v3(&mut self, s: f64) -> Vec3 {
        [self.u(-s, s), self.u(-s, s), self.u(-s, s)]
    }
    fn dir(&mut self) -> Vec3 {
        loop {
            let v = self.v3(1.0);
            let n = math::norm(v);
            if n > 0.1 && n <= 1.0 {
                return math::scale(v, 1.0 / n);
            }
        }
    }
}

fn scene_of(objects: Vec<Object>) -> Scene {
    let camera = Camera::new([0.0, 0.0, -20.0], [0.0; 3], [0.0, 1.0, 0.0], 60.0, 4, 4).unwrap();
    let medium = MediumRgb::grey(0.1, 0.2, Phase::Isotropic).unwrap();
    let light = Light::point([0.0, 30.0, 0.0]).unwrap();
    Scene::new(
        camera,
        medium,
        alloc::vec![(light, [1.0; 3])],
        objects,
        RenderSettings::default(),
    )
    .unwrap()
}

fn obj(shape: Shape) -> Object {
    Object {
        shape,
        albedo: [0.5; 3],
    }
}

fn bf_lit(scene: &Scene, p: Vec3, l: Vec3) -> bool {
    let w = math::sub(l, p);
    let r = math::norm(w);
    if r == 0.0 {
        return true;
    }
    !scene.occluded(p, math::scale(w, 1.0 / r), 0.0, r * (1.0 - 1e-12))
}

#[derive(Default, Debug)]
struct Tally {
    segments: usize,
    samples: usize,
    occluded: usize,
    near_end: usize,
    near_boundary: usize,
    max_end_dist: f64,
    /// Brute-force transitions located by bisection, and the largest
    /// relative distance of one from the nearest computed end.
    transitions: usize,
    max_transition_dist: f64,
}

impl Tally {
    /// Compares `spans` (normalised) with brute force on `[t0, min(t1, t0 + 60)]`.
    #[allow(clippy::too_many_arguments)]
    fn check(&mut self, scene: &Scene, spans: &[Span], l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64, what: &str) {
        let t1s = t1.min(t0 + 60.0);
        let scale = 1.0 + math::norm(math::sub(o, l));
        self.segments += 1;
        let mut prev: Option<(f64, bool)> = None;
        for k in 0..SAMPLES {
            let t = t0 + (t1s - t0) * (k as f64 + 0.5) / SAMPLES as f64;
            let p = math::add(o, math::scale(d, t));
            let iv_lit = !spans.iter().any(|s| t >= s.0 && t <= s.1);
            let bf = bf_lit(scene, p, l);
            if let Some((tp, bp)) = prev {
                if bp != bf {
                    // Bisect brute force down to a few ulps.
                    let (mut a, mut b) = (tp, t);
                    for _ in 0..60 {
                        let m = 0.5 * (a + b);
                        if bf_lit(scene, math::add(o, math::scale(d, m)), l) == bp {
                            a = m;
                        } else {
                            b = m;
                        }
                    }
                    let dist = spans
                        .iter()
                        .flat_map(|s| [s.0, s.1])
                        .filter(|e| e.is_finite())
                        .map(|e| (e - a).abs())
                        .fold(f64::INFINITY, f64::min);
                    self.transitions += 1;
                    self.max_transition_dist = self.max_transition_dist.max(dist / (scale + a.abs()));
                }
            }
            prev = Some((t, bf));
            self.samples += 1;
            self.occluded += !bf as usize;
            if iv_lit == bf {
                continue;
            }
            let delta = DELTA * (scale + t.abs());
            let end = spans
                .iter()
                .flat_map(|s| [s.0, s.1])
                .filter(|e| e.is_finite())
                .map(|e| (e - t).abs())
                .fold(f64::INFINITY, f64::min);
            if end <= delta {
                self.near_end += 1;
                self.max_end_dist = self.max_end_dist.max(end);
                continue;
            }
            let flips = (0..3).any(|a| {
                [-1.0, 1.0].iter().any(|sg| {
                    let mut q = p;
                    q[a] += sg * delta;
                    bf_lit(scene, q, l) != bf
                })
            });
            assert!(
                flips,
                "{what}: t = {t} brute force lit {bf}, intervals {spans:?}, l {l:?}, o {o:?}, d {d:?}, [{t0}, {t1}]"
            );
            self.near_boundary += 1;
        }
    }

    fn report(&self, what: &str) {
        self.report_within(what, DELTA)
    }

    fn report_within(&self, what: &str, tol: f64) {
        println!(
            "{what}: {} segments, {} shadow rays ({} occluded); disagreements: {} within {DELTA:e} rel of an end (max distance {:.2e}), {} at a brute-force boundary; {} brute-force transitions bisected, largest distance to a computed end {:.2e} rel",
            self.segments, self.samples, self.occluded, self.near_end, self.max_end_dist, self.near_boundary,
            self.transitions, self.max_transition_dist
        );
        assert!(
            self.occluded > self.samples / 50,
            "{what}: too few occluded samples to test anything"
        );
        assert!(
            self.transitions > self.segments / 4,
            "{what}: too few transitions to test the ends"
        );
        assert!(self.max_transition_dist < tol, "{what}: an end is off");
    }
}

fn spans_of(occ: &Occluder, l: Vec3, o: Vec3, d: Vec3, t0: f64, t1: f64) -> Vec<Span> {
    occluded_intervals(l, o, d, t0, t1, core::slice::from_ref(occ))
}

/// A random segment of one of the stressing kinds, around a point `c` of the
/// occluder seen from `l`.
fn segment(rng: &mut Rng, l: Vec3, c: Vec3, kind: usize) -> (Vec3, Vec3, f64, f64) {
    let g = math::sub(c, l);
    match kind % 4 {
        // Anywhere.
        0 => (rng.v3(8.0), rng.dir(), 0.0, rng.u(5.0, 30.0)),
        // Starting inside the shadow, behind the occluder.
        1 => {
            let o = math::add(l, math::scale(g, rng.u(1.3, 3.0)));
            (math::add(o, rng.v3(0.2)), rng.dir(), 0.0, rng.u(5.0, 30.0))
        }
        // Through the occluder.
        2 => {
            let o = math::add(c, math::scale(rng.dir(), 8.0));
            let d = math::normalize(math::sub(math::add(c, rng.v3(0.3)), o)).unwrap();
            (o, d, 0.0, 16.0)
        }
        // Unbounded, starting near the light.
        _ => (math::add(l, rng.v3(1.0)), rng.dir(), rng.u(0.0, 0.5), f64::INFINITY),
    }
}

#[test]
fn sphere_matches_brute_force() {
    let mut rng = Rng(11);
    let mut tally = Tally::default();
    let mut graze = Tally::default();
    for case in 0..240 {
        let c = rng.v3(3.0);
        let r = rng.u(0.3, 1.5);
        let l = match case % 6 {
            // Inside the ball.
            0 => math::add(c, math::scale(rng.dir(), 0.9 * r * rng.f())),
            // Just outside it.
            1 => math::add(c, math::scale(rng.dir(), r * (1.0 + 1e-3 * rng.f()))),
            _ => math::add(c, math::scale(rng.dir(), rng.u(1.5 * r, 8.0))),
        };
        let scene = scene_of(alloc::vec![obj(Shape::Sphere { center: c, radius: r })]);
        let occ = Occluder::Sphere { center: c, radius: r };
        for kind in 0..4 {
            let (o, d, t0, t1) = segment(&mut rng, l, c, kind);
            let spans = spans_of(&occ, l, o, d, t0, t1);
            tally.check(&scene, &spans, l, o, d, t0, t1, "sphere");
        }
        // Grazing: a line tangent to the shadow cone, and one along a generator.
        let e = math::sub(c, l);
        let dist = math::norm(e);
        if dist > r * 1.01 {
            let u = math::scale(e, 1.0 / dist);
            let side = math::normalize(math::cross(u, rng.dir())).unwrap();
            // Tangency point q: (q - c).(l - c) = R^2 on the sphere.
            let q = math::add(
                math::sub(c, math::scale(u, r * r / dist)),
                math::scale(side, r * math::sqrt(1.0 - (r / dist) * (r / dist))),
            );
            let gen = math::sub(q, l);
            let p = math::add(l, math::scale(gen, 2.0));
            let tangent = math::normalize(math::cross(math::sub(q, c), gen)).unwrap();
            for d in [tangent, math::normalize(gen).unwrap()] {
                let o = math::sub(p, math::scale(d, 5.0));
                let spans = spans_of(&occ, l, o, d, 0.0, 10.0);
                graze.check(&scene, &spans, l, o, d, 0.0, 10.0, "sphere graze");
            }
        }
    }
    tally.report("sphere");
    println!("sphere, grazing lines: {graze:?}");
    assert_eq!(
        tally.near_boundary, 0,
        "only grazing lines may disagree away from an end"
    );
}

#[test]
fn sphere_light_on_the_surface() {
    // Exactly on: F = (D - R)(D + R) = 0. Outside the ball, the half-space
    // behind the tangent plane y = 1 is occluded; inside the ball nothing.
    let occ = Occluder::Sphere {
        center: [0.0; 3],
        radius: 1.0,
    };
    let l = [0.0, 1.0, 0.0];
    let spans = spans_of(&occ, l, [-5.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0, 10.0);
    assert_eq!(spans, alloc::vec![(0.0, 4.0), (6.0, 10.0)]);
    let spans = spans_of(&occ, l, [-5.0, 1.5, 0.0], [1.0, 0.0, 0.0], 0.0, 10.0);
    assert!(spans.is_empty());
    let scene = scene_of(alloc::vec![obj(Shape::Sphere {
        center: [0.0; 3],
        radius: 1.0
    })]);
    let mut rng = Rng(5);
    let mut tally = Tally::default();
    for _ in 0..40 {
        let (o, d) = (rng.v3(4.0), rng.dir());
        let spans = spans_of(&occ, l, o, d, 0.0, 12.0);
        tally.check(&scene, &spans, l, o, d, 0.0, 12.0, "sphere, light on it");
    }
    // The brute force is the fuzzy side here: every shadow ray passes through
    // l on the sphere, and near the tangent plane it is nearly tangent there,
    // where intersect_sphere's roots carry sqrt(eps) R of rounding (the
    // discriminant cancels); divided by the sine of the line's angle to the
    // tangent plane that moved its transitions by up to 5.5e-6 (relative). The
    // intervals' ends are the exact plane crossings, checked above.
    tally.report_within("sphere, light on the surface", 1e-4);
}

#[test]
fn plane_matches_brute_force() {
    let mut rng = Rng(12);
    let mut tally = Tally::default();
    for case in 0..120 {
        let point = rng.v3(2.0);
        let normal = rng.dir();
        let l = if case % 10 == 0 { point } else { rng.v3(6.0) };
        let scene = scene_of(alloc::vec![obj(Shape::Plane { point, normal })]);
        let occ = Occluder::Plane { point, normal };
        for kind in 0..4 {
            let (o, d, t0, t1) = segment(&mut rng, l, point, kind);
            let spans = spans_of(&occ, l, o, d, t0, t1);
            if case % 10 == 0 {
                assert!(spans.is_empty(), "light in the plane casts no shadow");
            }
            tally.check(&scene, &spans, l, o, d, t0, t1, "plane");
        }
        // Parallel to the plane, on the far side: all occluded.
        let far = math::add(
            point,
            math::scale(normal, -math::dot(normal, math::sub(l, point)).signum()),
        );
        let d = math::normalize(math::cross(normal, rng.dir())).unwrap();
        if case % 10 != 0 {
            assert_eq!(spans_of(&occ, l, far, d, 0.0, 5.0), alloc::vec![(0.0, 5.0)]);
        }
    }
    tally.report("plane");
}

fn random_triangle(rng: &mut Rng) -> [Vec3; 3] {
    let c = rng.v3(2.0);
    [
        math::add(c, rng.v3(1.5)),
        math::add(c, rng.v3(1.5)),
        math::add(c, rng.v3(1.5)),
    ]
}

#[test]
fn triangle_matches_brute_force() {
    let mut rng = Rng(13);
    let mut tally = Tally::default();
    let mut graze = Tally::default();
    for case in 0..240 {
        let v = random_triangle(&mut rng);
        let c = math::scale(math::add(math::add(v[0], v[1]), v[2]), 1.0 / 3.0);
        let l = math::add(c, math::scale(rng.dir(), rng.u(1.0, 8.0)));
        let scene = scene_of(alloc::vec![obj(Shape::Triangles(alloc::vec![v]))]);
        let occ = Occluder::Triangle(v);
        for kind in 0..4 {
            let (o, d, t0, t1) = segment(&mut rng, l, c, kind);
            let spans = spans_of(&occ, l, o, d, t0, t1);
            tally.check(&scene, &spans, l, o, d, t0, t1, "triangle");
        }
        // Lines in the plane through the light and an edge (the shadow's
        // boundary), and grazing a vertex's shadow ray.
        let k = case % 3;
        let (a, b) = (v[k], v[(k + 1) % 3]);
        let m = math::add(a, math::scale(math::sub(b, a), rng.f()));
        let o = math::add(l, math::scale(math::sub(m, l), 1.5));
        let d = math::normalize(math::sub(b, a)).unwrap();
        let spans = spans_of(&occ, l, math::sub(o, math::scale(d, 5.0)), d, 0.0, 10.0);
        graze.check(
            &scene,
            &spans,
            l,
            math::sub(o, math::scale(d, 5.0)),
            d,
            0.0,
            10.0,
            "triangle edge plane",
        );
        let p = math::add(l, math::scale(math::sub(a, l), 2.0));
        let d = rng.dir();
        let o = math::sub(p, math::scale(d, 3.0));
        let spans = spans_of(&occ, l, o, d, 0.0, 6.0);
        graze.check(&scene, &spans, l, o, d, 0.0, 6.0, "triangle vertex");
    }
    tally.report("triangle");
    println!("triangle, lines in an edge plane or through a vertex's shadow ray: {graze:?}");
    assert_eq!(
        tally.near_boundary, 0,
        "only boundary lines may disagree away from an end"
    );
}

#[test]
fn degenerate_triangles_and_lights_in_their_plane_cast_nothing() {
    let l = [0.0, 1.0, 0.0];
    let o = [-3.0, -1.0, 0.2];
    let d = [1.0, 0.0, 0.0];
    let line = Occluder::Triangle([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]);
    let point = Occluder::Triangle([[0.5, 0.0, 0.0]; 3]);
    let in_plane = Occluder::Triangle([[-1.0, 1.0, -1.0], [1.0, 1.0, -1.0], [0.0, 1.0, 1.0]]);
    for occ in [line, point, in_plane] {
        assert!(spans_of(&occ, l, o, d, 0.0, f64::INFINITY).is_empty(), "{occ:?}");
    }
}

#[test]
fn box_matches_brute_force_and_its_triangles() {
    let mut rng = Rng(14);
    let mut tally = Tally::default();
    let mut worst_vs_triangles = 0.0f64;
    for case in 0..160 {
        let min = rng.v3(2.0);
        let max = math::add(min, [rng.u(0.2, 2.0), rng.u(0.2, 2.0), rng.u(0.2, 2.0)]);
        let xf = Transform::new(
            rng.v3(1.0),
            rng.u(-180.0, 180.0),
            [rng.u(0.5, 2.0), rng.u(0.5, 2.0), rng.u(0.5, 2.0)],
        )
        .unwrap();
        let tris = box_triangles(min, max, &xf);
        let c = xf.apply(math::scale(math::add(min, max), 0.5));
        let l = if case % 8 == 0 {
            // Inside.
            xf.apply(math::add(
                min,
                [
                    (max[0] - min[0]) * rng.u(0.1, 0.9),
                    (max[1] - min[1]) * rng.u(0.1, 0.9),
                    (max[2] - min[2]) * rng.u(0.1, 0.9),
                ],
            ))
        } else {
            math::add(c, math::scale(rng.dir(), rng.u(3.0, 8.0)))
        };
        let scene = scene_of(alloc::vec![obj(Shape::Triangles(tris.to_vec()))]);
        let occ = Occluder::Box {
            min,
            max,
            transform: xf,
        };
        let as_tris: Vec<Occluder> = tris.iter().map(|t| Occluder::Triangle(*t)).collect();
        for kind in 0..4 {
            let (o, d, t0, t1) = segment(&mut rng, l, c, kind);
            let spans = spans_of(&occ, l, o, d, t0, t1);
            assert!(spans.len() <= 2 && (spans.len() <= 1 || case % 8 == 0), "{spans:?}");
            tally.check(&scene, &spans, l, o, d, t0, t1, "box");
            let union = occluded_intervals(l, o, d, t0, t1, &as_tris);
            assert_eq!(union.len(), spans.len(), "box {spans:?} vs its triangles {union:?}");
            for (a, b) in spans.iter().zip(&union) {
                for (x, y) in [(a.0, b.0), (a.1, b.1)] {
                    if x != y {
                        worst_vs_triangles = worst_vs_triangles.max((x - y).abs() / (1.0 + x.abs()));
                    }
                }
            }
        }
    }
    tally.report("box");
    println!("box vs the union of its 12 triangles: largest relative end difference {worst_vs_triangles:.2e}");
    assert!(worst_vs_triangles < 1e-9);
}

#[test]
fn box_light_on_a_face_an_edge_a_corner() {
    let (min, max) = ([-1.0; 3], [1.0; 3]);
    let xf = Transform::default();
    let occ = Occluder::Box {
        min,
        max,
        transform: xf,
    };
    let scene = scene_of(alloc::vec![obj(Shape::Triangles(
        box_triangles(min, max, &xf).to_vec()
    ))]);
    // On the top face: below y = 1 and outside the box is occluded.
    let spans = spans_of(&occ, [0.0, 1.0, 0.0], [-5.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0, 10.0);
    assert_eq!(spans, alloc::vec![(0.0, 4.0), (6.0, 10.0)]);
    let mut rng = Rng(15);
    let mut tally = Tally::default();
    for l in [[0.3, 1.0, -0.2], [1.0, 1.0, 0.0], [1.0, 1.0, 1.0]] {
        for _ in 0..30 {
            let (o, d) = (rng.v3(4.0), rng.dir());
            let spans = spans_of(&occ, l, o, d, 0.0, 12.0);
            tally.check(&scene, &spans, l, o, d, 0.0, 12.0, "box, light on it");
        }
    }
    tally.report("box, light on the surface");
}

/// A soup of small triangles around the origin.
fn soup(rng: &mut Rng, n: usize) -> Vec<Triangle> {
    (0..n)
        .map(|i| {
            let c = rng.v3(5.0);
            Triangle::new(
                [
                    math::add(c, rng.v3(0.4)),
                    math::add(c, rng.v3(0.4)),
                    math::add(c, rng.v3(0.4)),
                ],
                i as u32,
            )
        })
        .collect()
}

#[test]
fn mesh_query_equals_the_linear_scan_bit_for_bit() {
    let mut rng = Rng(16);
    let tris = soup(&mut rng, 3000);
    let bvh = Bvh::build(tris.clone());
    let (mut tested, mut total, mut nonempty) = (0u64, 0u64, 0usize);
    for k in 0..400 {
        let l = if k % 4 == 0 { rng.v3(4.0) } else { rng.v3(12.0) };
        let (o, d) = (rng.v3(12.0), rng.dir());
        let (t0, t1) = if k % 3 == 0 {
            (0.0, f64::INFINITY)
        } else {
            (rng.u(0.0, 2.0), rng.u(2.0, 25.0))
        };
        let mut a = Vec::new();
        let mut b = Vec::new();
        tested += bvh_occluded(&bvh, l, o, d, t0, t1, &mut a) as u64;
        total += tris.len() as u64;
        linear_occluded(&tris, l, o, d, t0, t1, &mut b);
        let scale = math::norm(math::sub(o, l));
        normalize(&mut a, t0, t1, scale);
        normalize(&mut b, t0, t1, scale);
        assert_eq!(a, b, "segment {k}");
        nonempty += !a.is_empty() as usize;
    }
    println!(
        "mesh: 400 segments, BVH query tested {:.1}% of the triangles the linear scan tests; {nonempty} segments shadowed",
        100.0 * tested as f64 / total as f64
    );
    assert!(nonempty > 100);
}

#[test]
fn mesh_matches_brute_force() {
    let mut rng = Rng(17);
    let tris = soup(&mut rng, 300);
    let scene = scene_of(alloc::vec![obj(Shape::Triangles(
        tris.iter()
            .map(|t| [t.v0, math::add(t.v0, t.e1), math::add(t.v0, t.e2)])
            .collect()
    ))]);
    let mut tally = Tally::default();
    for k in 0..60 {
        let l = rng.v3(9.0);
        let (o, d) = (rng.v3(9.0), rng.dir());
        let (t0, t1) = if k % 3 == 0 { (0.0, f64::INFINITY) } else { (0.0, 20.0) };
        let mut a = Vec::new();
        bvh_occluded(&scene.bvh, l, o, d, t0, t1, &mut a);
        normalize(&mut a, t0, t1, math::norm(math::sub(o, l)));
        tally.check(&scene, &a, l, o, d, t0, t1, "mesh");
    }
    tally.report("mesh");
}

#[test]
fn normalize_merges_and_drops_slivers_and_is_order_free() {
    let mut v = alloc::vec![
        (5.0, 6.0),
        (1.0, 2.0),
        (2.0 + 1e-13, 3.0),
        (-1.0, 0.5),
        (7.0, 7.0 + 1e-14),
        (9.5, 20.0)
    ];
    let mut w = v.clone();
    w.reverse();
    normalize(&mut v, 0.0, 10.0, 1.0);
    normalize(&mut w, 0.0, 10.0, 1.0);
    assert_eq!(v, alloc::vec![(0.0, 0.5), (1.0, 3.0), (5.0, 6.0), (9.5, 10.0)]);
    assert_eq!(v, w);
    let lit = complement(&v, 0.0, 10.0, 1.0);
    assert_eq!(lit, alloc::vec![(0.5, 1.0), (3.0, 5.0), (6.0, 9.5)]);
    // Unbounded ends stay unbounded and are not dropped.
    let mut u = alloc::vec![(3.0, f64::INFINITY)];
    normalize(&mut u, 0.0, f64::INFINITY, 1.0);
    assert_eq!(u, alloc::vec![(3.0, f64::INFINITY)]);
    assert_eq!(complement(&u, 0.0, f64::INFINITY, 1.0), alloc::vec![(0.0, 3.0)]);
    assert_eq!(
        complement(&[], 0.0, f64::INFINITY, 1.0),
        alloc::vec![(0.0, f64::INFINITY)]
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]
    /// No NaN and well-formed output for any finite input, degenerate ones included.
    #[test]
    fn spans_are_sorted_disjoint_and_inside(
        l in proptest::array::uniform3(-5.0f64..5.0),
        o in proptest::array::uniform3(-5.0f64..5.0),
        d in proptest::array::uniform3(-1.0f64..1.0),
        c in proptest::array::uniform3(-3.0f64..3.0),
        r in 0.01f64..3.0,
        v in proptest::array::uniform3(proptest::array::uniform3(-3.0f64..3.0)),
        t1 in 0.0f64..50.0,
    ) {
        let Some(d) = math::normalize(d) else { return Ok(()); };
        let occ = [
            Occluder::Sphere { center: c, radius: r },
            Occluder::Plane { point: c, normal: v[0] },
            Occluder::Triangle(v),
            Occluder::Box { min: c, max: math::add(c, [r; 3]), transform: Transform::default() },
        ];
        for t1 in [t1, f64::INFINITY] {
            let s = occluded_intervals(l, o, d, 0.0, t1, &occ);
            let lit = lit_intervals(l, o, d, 0.0, t1, &occ);
            for w in s.windows(2).chain(lit.windows(2)) {
                proptest::prop_assert!(w[0].1 < w[1].0);
            }
            for x in s.iter().chain(&lit) {
                proptest::prop_assert!(!x.0.is_nan() && !x.1.is_nan() && 0.0 <= x.0 && x.0 <= x.1 && x.1 <= t1);
            }
        }
    }

    /// A sphere's intervals agree with brute force at random points of random segments.
    #[test]
    fn sphere_point_classification(
        l in proptest::array::uniform3(-6.0f64..6.0),
        o in proptest::array::uniform3(-6.0f64..6.0),
        d in proptest::array::uniform3(-1.0f64..1.0),
        r in 0.2f64..2.0,
        ts in proptest::collection::vec(0.0f64..20.0, 16),
    ) {
        let Some(d) = math::normalize(d) else { return Ok(()); };
        let c = [0.5, -0.25, 0.125];
        let scene = scene_of(alloc::vec![obj(Shape::Sphere { center: c, radius: r })]);
        let s = spans_of(&Occluder::Sphere { center: c, radius: r }, l, o, d, 0.0, 20.0);
        let mut tally = Tally::default();
        for t in ts {
            // One sample at t, through the same tolerance rules.
            let p = math::add(o, math::scale(d, t));
            let lit = !s.iter().any(|x| t >= x.0 && t <= x.1);
            if lit != bf_lit(&scene, p, l) {
                tally.check(&scene, &s, l, o, d, 0.0, 20.0, "sphere (proptest)");
            }
        }
    }
}

/// The integrand of conventions.md section 1 at `t`, unit intensity.
fn integrand(ray: &Ray, m: &Medium, light: &Light, t: f64) -> f64 {
    let p = ray.at(t);
    let w = math::sub(p, light.position());
    let r = math::norm(w);
    let mu = -math::dot(w, ray.direction()) / r;
    m.sigma_s() * math::exp(-m.sigma_t() * (t - ray.t_min())) * light.profile_towards(p) * math::exp(-m.sigma_t() * r)
        / (r * r)
        * m.phase().eval(mu)
}

#[test]
fn additive_over_a_split_with_the_attenuation_from_t_min() {
    let ray = Ray::new([0.3, -1.0, -4.0], [0.1, 0.05, 1.0], 0.5, 25.0).unwrap();
    let medium = Medium::new(0.1, 0.3, Phase::hg(0.6).unwrap()).unwrap();
    let light = Light::spot([1.0, 2.0, 5.0], [0.0, -1.0, 0.1], Profile::cone(25.0, 50.0).unwrap()).unwrap();
    for method in [Method::Reference, Method::Auto { tolerance: 1e-10 }] {
        let whole = airlight(&ray, &medium, &light, &method).unwrap();
        let split = [(0.5, 3.0), (3.0, 4.25), (4.25, 11.0), (11.0, 25.0)];
        let sum = airlight_over_intervals(&ray, &medium, &light, &split, &method).unwrap();
        let rel = (sum.value - whole.value).abs() / whole.value;
        assert!(rel < 1e-9, "{method:?}: {} vs {} ({rel:e})", sum.value, whole.value);
        // Without the factor e^{-sigma_t (a - t_min)} the sum would be far off.
        let naive: f64 = split
            .iter()
            .map(|&(a, b)| {
                airlight(
                    &Ray::new(ray.origin(), ray.direction_raw(), a, b).unwrap(),
                    &medium,
                    &light,
                    &method,
                )
                .unwrap()
                .value
            })
            .sum();
        assert!((naive - whole.value) / whole.value > 0.1);
        assert!(sum.error_estimate >= 0.0 && sum.error_estimate.is_finite());
    }
    // One interval equal to the ray is the unshadowed answer, bit for bit.
    let m = Method::Auto { tolerance: 1e-6 };
    let one = airlight_over_intervals(&ray, &medium, &light, &[(0.5, 25.0)], &m).unwrap();
    assert_eq!(one, airlight(&ray, &medium, &light, &m).unwrap());
}

#[test]
fn occluded_airlight_matches_a_shadow_ray_quadrature() {
    // Midpoint rule over t with a brute-force shadow ray at every node,
    // against the evaluator over the exact lit intervals.
    let ray = Ray::new([-6.0, -0.5, 0.3], [1.0, 0.02, 0.0], 0.0, 14.0).unwrap();
    let medium = Medium::new(0.08, 0.12, Phase::hg(0.3).unwrap()).unwrap();
    let light = Light::point([0.2, 3.5, 0.0]).unwrap();
    let min = [-0.6, 0.0, -0.6];
    let max = [0.6, 0.4, 0.6];
    let xf = Transform::new([2.0, 1.0, 0.0], 30.0, [1.0; 3]).unwrap();
    let tri = [[-3.0, 2.0, -1.0], [-2.0, 2.2, 1.0], [-1.5, 1.8, 0.0]];
    let occluders = [
        Occluder::Sphere {
            center: [-1.0, 1.5, 0.2],
            radius: 0.5,
        },
        Occluder::Box {
            min,
            max,
            transform: xf,
        },
        Occluder::Triangle(tri),
        Occluder::Plane {
            point: [0.0, -2.0, 0.0],
            normal: [0.05, 1.0, 0.0],
        },
    ];
    let scene = scene_of(alloc::vec![
        obj(Shape::Sphere {
            center: [-1.0, 1.5, 0.2],
            radius: 0.5
        }),
        obj(Shape::Triangles(box_triangles(min, max, &xf).to_vec())),
        obj(Shape::Triangles(alloc::vec![tri])),
        obj(Shape::Plane {
            point: [0.0, -2.0, 0.0],
            normal: [0.05, 1.0, 0.0]
        }),
    ]);
    let got = airlight_occluded(&ray, &medium, &light, &occluders, &Method::Auto { tolerance: 1e-10 }).unwrap();
    let open = airlight(&ray, &medium, &light, &Method::Reference).unwrap().value;
    let n = 400_000;
    let h = ray.t_max() / n as f64;
    let mut sum = 0.0;
    for k in 0..n {
        let t = (k as f64 + 0.5) * h;
        if bf_lit(&scene, ray.at(t), light.position()) {
            sum += integrand(&ray, &medium, &light, t);
        }
    }
    sum *= h;
    let rel = (got.value - sum).abs() / got.value;
    println!(
        "occluded air-light {:.12e} vs shadow-ray midpoint (4e5 nodes) {sum:.12e}: rel {rel:.2e}; unshadowed {open:.6e}",
        got.value
    );
    assert!(got.value < 0.8 * open, "the occluders must matter");
    assert!(rel < 2e-5, "{rel}");
}

fn render_scene(objects: Vec<Object>, light: Light, shadows: bool) -> Scene {
    let camera = Camera::new([0.0, 1.0, -6.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], 60.0, 8, 6).unwrap();
    let medium = MediumRgb::new([0.05, 0.06, 0.07], [0.1, 0.11, 0.12], Phase::hg(0.4).unwrap()).unwrap();
    let settings = RenderSettings {
        volumetric_shadows: shadows,
        ..RenderSettings::default()
    };
    Scene::new(
        camera,
        medium,
        alloc::vec![(light, [10.0, 8.0, 6.0])],
        objects,
        settings,
    )
    .unwrap()
}

#[test]
fn render_darkens_the_fog_behind_a_ball_and_nothing_else_changes() {
    let ball = || {
        obj(Shape::Sphere {
            center: [0.0, 2.0, 0.0],
            radius: 0.4,
        })
    };
    let light = Light::point([0.0, 3.5, 0.0]).unwrap();
    let on = render_scene(alloc::vec![ball()], light, true);
    let off = render_scene(alloc::vec![ball()], light, false);
    // A ray under the ball, through its shadow.
    let (o, d) = ([-3.0, 0.5, 0.0], [1.0, 0.0, 0.0]);
    let a = on.trace(o, d).unwrap();
    let b = off.trace(o, d).unwrap();
    assert!(a.airlight[0] < 0.9 * b.airlight[0], "{a:?} {b:?}");
    // Off: the unshadowed air-light exactly.
    let ray = Ray::new(o, d, 0.0, f64::INFINITY).unwrap();
    let want = airlight_rgb(&ray, &off.medium, &light, [10.0, 8.0, 6.0], &off.settings.method).unwrap();
    assert_eq!(b.airlight, want);
    // On, against the sum over the lit intervals computed here.
    let lit = lit_intervals(
        light.position(),
        o,
        d,
        0.0,
        f64::INFINITY,
        &[Occluder::Sphere {
            center: [0.0, 2.0, 0.0],
            radius: 0.4,
        }],
    );
    assert_eq!(lit.len(), 2);
    let mut want = [0.0; 3];
    for (c, w) in want.iter_mut().enumerate() {
        let e = airlight_over_intervals(&ray, &on.medium.channel(c), &light, &lit, &on.settings.method).unwrap();
        *w = e.value * [10.0, 8.0, 6.0][c];
    }
    for c in 0..3 {
        assert!((a.airlight[c] - want[c]).abs() <= 1e-12 * want[c], "{a:?} {want:?}");
    }
    // A ray the shadow does not reach: bit for bit the same with and without.
    let (o, d) = ([-3.0, 3.0, 0.0], [1.0, 0.0, 0.0]);
    assert_eq!(on.trace(o, d).unwrap(), off.trace(o, d).unwrap());
    // The per-light switch.
    let mut on2 = on.clone();
    on2.set_light_volumetric_shadows(0, false);
    assert_eq!(on2.trace([-3.0, 0.5, 0.0], [1.0, 0.0, 0.0]).unwrap(), b);
}

#[test]
fn occluders_outside_a_spot_cone_are_dropped_once_per_scene() {
    let spot = Light::spot([0.0, 4.0, 0.0], [0.0, -1.0, 0.0], Profile::cone(10.0, 20.0).unwrap()).unwrap();
    let tri = |x: f64| {
        obj(Shape::Triangles(alloc::vec![[
            [x, 1.0, 0.0],
            [x + 0.2, 1.0, 0.0],
            [x, 1.0, 0.2]
        ]]))
    };
    let objects = alloc::vec![
        obj(Shape::Sphere {
            center: [4.0, 1.0, 0.0],
            radius: 0.5
        }),
        obj(Shape::Sphere {
            center: [0.2, 1.0, 0.0],
            radius: 0.3
        }),
        tri(5.0),
        tri(0.1),
        obj(Shape::Plane {
            point: [0.0, 6.0, 0.0],
            normal: [0.0, 1.0, 0.0]
        }),
    ];
    let s = render_scene(objects, spot, true);
    let ls = &s.light_shadows[0];
    assert_eq!(ls.spheres, alloc::vec![1]);
    assert!(
        ls.planes.is_empty(),
        "the plane above the downward spot is never lit beyond"
    );
    assert_eq!(ls.mesh.as_ref().unwrap().triangles.len(), 1);
    // A spot with nothing in its cone costs nothing: no occluder left.
    let empty = render_scene(
        alloc::vec![obj(Shape::Sphere {
            center: [4.0, 1.0, 0.0],
            radius: 0.5
        })],
        spot,
        true,
    );
    assert!(empty.light_shadows[0].is_empty(&empty.bvh));
}
