//! Proptest strategies over the whole valid input space of the air-light
//! (STYLE item 6: the domains and their edge points, declared beside the
//! tests that use them).
//!
//! Every length is drawn in units of `ell`, the segment's length (itself
//! log-uniform in [`ELL`]): the physics depends on ratios only, and the
//! scaling property of `tests/stress.rs` checks that.
//!
//! | quantity | domain (units of `ell`) | edges drawn on purpose |
//! |---|---|---|
//! | `sigma_t` | [`TAU`]: 1e-9 .. 1e3 (optical depth of the segment) | both ends |
//! | `sigma_s / sigma_t` | (0, 1] | 1 |
//! | `h` (light to ray line) | [`H`]: 1e-9 .. 1e5 | both ends |
//! | origin distance from 0 | [`ORIGIN`]: 0, 1e-6 .. 1e6 | 0, 1e6 |
//! | `t_min` | 0, +-0.5 .. 10, +-1e6 | 0, +-1e6 |
//! | foot of the perpendicular | behind (`t_min - 1e-9 .. 1e5`), beside, ahead (`t_max + 1e-9 .. 1e5`) | the two ends |
//! | segment | bounded (`t_max = t_min + ell`), empty (`t_max = t_min`), unbounded | |
//! | `|g|`, `|k|` | < [`G_MAX`] = 0.9999 | 0, +-0.9999 |
//! | cos_power exponent | 0.1 .. [`EXP_MAX`] = 10000 | 1, 2, 1000, 10000 |
//! | cone outer angle | 0.01 .. 90 degrees | 0.01, 90; inner 0 and inner close to outer |
//! | light axis | at the segment (within a few cone widths), random, straight away, perpendicular to the ray at its line | |
#![allow(dead_code)]

use airlight_core::{Light, Medium, Phase, Profile, Ray};
use proptest::prelude::*;

pub const ELL: (f64, f64) = (1e-3, 1e3);
pub const TAU: (f64, f64) = (1e-9, 1e3);
pub const H: (f64, f64) = (1e-9, 1e5);
pub const ORIGIN: (f64, f64) = (1e-6, 1e6);
pub const G_MAX: f64 = 0.9999;
pub const EXP_MAX: f64 = 10000.0;
pub const CONE_MIN_DEG: f64 = 0.01;

/// One query, in plain numbers (so that a failure prints as something that
/// can be pasted into a regression test).
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    pub origin: [f64; 3],
    pub direction: [f64; 3],
    pub t_min: f64,
    pub t_max: f64,
    pub sigma_s: f64,
    pub sigma_t: f64,
    pub phase: Phase,
    pub position: [f64; 3],
    pub axis: [f64; 3],
    pub profile: Profile,
}

impl Query {
    pub fn ray(&self) -> Ray {
        Ray::new(self.origin, self.direction, self.t_min, self.t_max).unwrap()
    }
    pub fn medium(&self) -> Medium {
        Medium::new(self.sigma_s, self.sigma_t, self.phase).unwrap()
    }
    pub fn light(&self) -> Light {
        match self.profile {
            Profile::Uniform => Light::point(self.position).unwrap(),
            p => Light::spot(self.position, self.axis, p).unwrap(),
        }
    }
    /// The same query on `[t_min, t_max]`.
    pub fn with_segment(&self, t_min: f64, t_max: f64) -> Query {
        Query {
            t_min,
            t_max,
            ..self.clone()
        }
    }
}

/// Log-uniform on `[lo, hi]`, with both ends drawn on purpose.
pub fn log_uniform(lo: f64, hi: f64) -> BoxedStrategy<f64> {
    prop_oneof![
        1 => Just(lo),
        1 => Just(hi),
        8 => (lo.ln()..=hi.ln()).prop_map(f64::exp),
    ]
    .boxed()
}

pub fn unit_vector() -> BoxedStrategy<[f64; 3]> {
    prop_oneof![
        1 => prop::sample::select(vec![
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, -1.0],
            [1.0, 1.0, 1.0],
        ])
        .prop_map(norm),
        4 => (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
            .prop_filter("not too short", |(x, y, z)| x * x + y * y + z * z > 1e-2)
            .prop_map(|(x, y, z)| norm([x, y, z])),
    ]
    .boxed()
}

pub fn asymmetry() -> BoxedStrategy<f64> {
    prop_oneof![
        1 => Just(0.0),
        1 => Just(G_MAX),
        1 => Just(-G_MAX),
        6 => -G_MAX..=G_MAX,
    ]
    .boxed()
}

pub fn phase() -> BoxedStrategy<Phase> {
    prop_oneof![
        Just(Phase::Isotropic),
        Just(Phase::Rayleigh),
        asymmetry().prop_map(|g| Phase::HenyeyGreenstein { g }),
        asymmetry().prop_map(|k| Phase::Schlick { k }),
        (
            asymmetry(),
            asymmetry(),
            prop_oneof![Just(0.0), Just(1.0), 0.0f64..=1.0]
        )
            .prop_map(|(g1, g2, weight)| Phase::DoubleHg { g1, g2, weight }),
        asymmetry().prop_map(|g| Phase::CornetteShanks { g }),
    ]
    .boxed()
}

pub fn profile() -> BoxedStrategy<Profile> {
    let exponent = prop_oneof![
        1 => Just(1.0),
        1 => Just(2.0),
        1 => Just(1000.0),
        1 => Just(EXP_MAX),
        6 => log_uniform(0.1, EXP_MAX),
    ];
    let cone = (
        log_uniform(CONE_MIN_DEG, 90.0),
        prop_oneof![Just(0.0), Just(0.999), 0.0f64..1.0],
    )
        .prop_map(|(outer, frac)| Profile::cone(outer * frac, outer).unwrap());
    prop_oneof![
        2 => Just(Profile::Uniform),
        2 => exponent.prop_map(|e| Profile::cos_power(e).unwrap()),
        3 => cone,
    ]
    .boxed()
}

/// Where the foot of the perpendicular lies, as `(x_h - t_min) / ell`.
pub fn foot() -> BoxedStrategy<f64> {
    prop_oneof![
        1 => Just(0.0),
        1 => Just(1.0),
        3 => log_uniform(1e-9, 1e5).prop_map(|a| -a),
        3 => 0.0f64..1.0,
        3 => log_uniform(1e-9, 1e5).prop_map(|a| 1.0 + a),
    ]
    .boxed()
}

#[derive(Clone, Copy, Debug)]
pub enum Segment {
    Bounded,
    Empty,
    Unbounded,
}

pub fn segment() -> BoxedStrategy<Segment> {
    prop_oneof![8 => Just(Segment::Bounded), 1 => Just(Segment::Empty), 3 => Just(Segment::Unbounded)].boxed()
}

/// The whole valid space (see the module table).
pub fn query() -> BoxedStrategy<Query> {
    let geometry = (
        log_uniform(ELL.0, ELL.1),
        prop_oneof![1 => Just(0.0), 4 => log_uniform(ORIGIN.0, ORIGIN.1)],
        unit_vector(),
        unit_vector(),
        prop_oneof![
            3 => Just(0.0),
            2 => -10.0f64..10.0,
            1 => Just(1e6),
            1 => Just(-1e6),
        ],
        segment(),
        foot(),
        log_uniform(H.0, H.1),
        unit_vector(),
    );
    let light = (
        log_uniform(TAU.0, TAU.1),
        prop_oneof![1 => Just(1.0), 3 => 0.01f64..=1.0],
        phase(),
        profile(),
        // axis: 0 at the segment, 1 random, 2 away from it, 3 perpendicular to
        // the ray, at its line (the profile's value at t = inf is its value
        // at cos_l = 0: a cos^e zero, the 90 degree cone's edge, at nu = 0)
        prop_oneof![5 => Just(0u8), 2 => Just(1u8), 1 => Just(2u8), 1 => Just(3u8)],
        -0.5f64..1.5,
        unit_vector(),
        0.0f64..3.0,
        prop::bool::weighted(0.75),
    );
    (geometry, light)
        .prop_map(
            |(
                (ell, omag, odir, d, t0, seg, foot, h, nrand),
                (tau, albedo, phase, profile, aim, b, arand, spread, visible),
            )| {
                let origin = scale(odir, omag * ell);
                let t_min = t0 * ell;
                let t_max = match seg {
                    Segment::Bounded => t_min + ell,
                    Segment::Empty => t_min,
                    Segment::Unbounded => f64::INFINITY,
                };
                // three times in four, keep the light within 600 optical depths of
                // the segment, so that most cases are not underflow to 0
                let (foot, h) = if visible && tau * (foot.abs() + h) > 600.0 {
                    let f = 600.0 / (tau * (foot.abs() + h));
                    (foot * f, h * f)
                } else {
                    (foot, h)
                };
                let x_h = t_min + foot * ell;
                // a unit normal to d
                let mut n = sub(nrand, scale(d, dot(nrand, d)));
                if dot(n, n) < 1e-6 {
                    // the coordinate axis least aligned with d
                    let i = (0..3)
                        .min_by(|&i, &j| d[i].abs().partial_cmp(&d[j].abs()).unwrap())
                        .unwrap();
                    let mut e = [0.0; 3];
                    e[i] = 1.0;
                    n = sub(e, scale(d, dot(e, d)));
                }
                let n = norm(n);
                let position = add(add(origin, scale(d, x_h)), scale(n, h * ell));
                let sigma_t = tau / ell;
                let angle = match profile {
                    Profile::Cone(c) => c.outer_deg().to_radians(),
                    Profile::CosPower { exponent } => (1.0 / exponent.max(1.0)).sqrt(),
                    Profile::Uniform => 0.0,
                    Profile::Tabulated(t) => t.cos_dark_below().max(0.0).acos(),
                };
                let target = add(origin, scale(d, t_min + b * ell));
                let towards = sub(target, position);
                let axis = match aim {
                    0 if dot(towards, towards) > 0.0 => {
                        let a = norm(towards);
                        let p = norm(add(a, scale(arand, angle * spread)));
                        if p.iter().all(|x| x.is_finite()) {
                            p
                        } else {
                            a
                        }
                    }
                    2 if dot(towards, towards) > 0.0 => scale(norm(towards), -1.0),
                    3 => {
                        let to_line = sub(origin, position);
                        let p = sub(to_line, scale(d, dot(to_line, d)));
                        if dot(p, p) > 0.0 {
                            norm(p)
                        } else {
                            arand
                        }
                    }
                    _ => arand,
                };
                Query {
                    origin,
                    direction: d,
                    t_min,
                    t_max,
                    sigma_s: sigma_t * albedo,
                    sigma_t,
                    phase,
                    position,
                    axis,
                    profile,
                }
            },
        )
        .boxed()
}

pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}
pub fn norm(a: [f64; 3]) -> [f64; 3] {
    scale(a, 1.0 / dot(a, a).sqrt())
}
pub fn len(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// A rotation matrix from a unit quaternion (drawn uniformly on the 3-sphere).
pub fn rotation() -> BoxedStrategy<[[f64; 3]; 3]> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
        .prop_filter("quaternion not too short", |(a, b, c, d)| {
            a * a + b * b + c * c + d * d > 1e-2
        })
        .prop_map(|(a, b, c, d)| {
            let n = (a * a + b * b + c * c + d * d).sqrt();
            let (w, x, y, z) = (a / n, b / n, c / n, d / n);
            [
                [
                    1.0 - 2.0 * (y * y + z * z),
                    2.0 * (x * y - w * z),
                    2.0 * (x * z + w * y),
                ],
                [
                    2.0 * (x * y + w * z),
                    1.0 - 2.0 * (x * x + z * z),
                    2.0 * (y * z - w * x),
                ],
                [
                    2.0 * (x * z - w * y),
                    2.0 * (y * z + w * x),
                    1.0 - 2.0 * (x * x + y * y),
                ],
            ]
        })
        .boxed()
}

pub fn apply(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}
