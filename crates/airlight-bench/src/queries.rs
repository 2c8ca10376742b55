//! The query categories, drawn from a fixed seed.
//!
//! Every query is a ray segment, a homogeneous medium and a light of unit
//! intensity. A category fixes one or two axes and draws the others:
//!
//! | group | categories | fixed | drawn |
//! |---|---|---|---|
//! | phase x thickness | `thin-P`, `thick-P` for P in isotropic, rayleigh, hg0.5, hg0.9, hg0.99, schlick, double_hg | point light, ray far from the light (h / distance 0.1 to 1); thin: `H = sigma_t h` log-uniform in [1e-3, 1], thick: in [10, 100] | segment, distance |
//! | light x geometry | `point-G`, `cos_power-G`, `cone-G` for G in far, near, grazing | far: h / distance in [0.1, 1]; near: 1e-3 (x [0.5, 2]); grazing: [1e-6, 1e-4] | phase (all seven), H log-uniform in [1e-3, 1e2] (capped at 600 h / distance, past which `e^{-sigma_t distance}` underflows), exponent log-uniform in [1, 100], cone angles |
//! | segment | `finite`, `unbounded` | the segment kind | everything |
//!
//! Everywhere else a segment is finite or unbounded with probability 1/2;
//! `t_min` is 0 (3/4) or up to 0.3 distances; the light is ahead of the
//! origin (foot of the perpendicular at `t > 0`) with probability 3/4; a
//! spot's axis aims at a random point of the segment, perturbed. A query is
//! drawn again when its reference value is zero or below 1e-280 (a spot
//! whose cone the ray misses, an underflow), so that relative errors mean
//! something.

use airlight_core::{airlight, Light, Medium, Method, Phase, Profile, Ray};

/// SplitMix64: small, deterministic, well mixed.
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform on [0, 1).
    pub fn f(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    pub fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.f()
    }
    pub fn log_uniform(&mut self, a: f64, b: f64) -> f64 {
        (a.ln() + (b.ln() - a.ln()) * self.f()).exp()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.f() * n as f64) as usize % n
    }
    pub fn unit(&mut self) -> [f64; 3] {
        let z = self.uniform(-1.0, 1.0);
        let phi = self.uniform(0.0, std::f64::consts::TAU);
        let s = (1.0 - z * z).max(0.0).sqrt();
        [s * phi.cos(), s * phi.sin(), z]
    }
}

/// One benchmark query with its reference value.
#[derive(Clone, Debug)]
pub struct Query {
    pub ray: Ray,
    pub medium: Medium,
    pub light: Light,
    /// The `reference` evaluator's value.
    pub reference: f64,
    /// `sigma_t h`.
    pub big_h: f64,
    /// `(v_a, v_b)`: the first reformulation's variable at both ends (`v_b` infinite for an unbounded ray).
    pub v_range: (f64, f64),
}

/// A named set of queries.
#[derive(Clone, Debug)]
pub struct Category {
    pub name: String,
    pub group: &'static str,
    /// One line on what is in it.
    pub description: String,
    /// True for the thick categories of the targets (`H >= 10` on every query).
    pub thick: bool,
    /// True for isotropic phase and point light (the isotropic targets).
    pub isotropic: bool,
    /// True where the closed form applies (isotropic, Rayleigh or Schlick phase, point light).
    pub closed_form: bool,
    pub queries: Vec<Query>,
}

pub const PHASES: [&str; 7] = [
    "isotropic",
    "rayleigh",
    "hg0.5",
    "hg0.9",
    "hg0.99",
    "schlick",
    "double_hg",
];
pub const LIGHTS: [&str; 3] = ["point", "cos_power", "cone"];
pub const GEOMETRIES: [&str; 3] = ["far", "near", "grazing"];

pub fn phase(name: &str, rng: &mut Rng) -> Phase {
    match name {
        "isotropic" => Phase::Isotropic,
        "rayleigh" => Phase::Rayleigh,
        "hg0.5" => Phase::hg(0.5).unwrap(),
        "hg0.9" => Phase::hg(0.9).unwrap(),
        "hg0.99" => Phase::hg(0.99).unwrap(),
        "schlick" => Phase::schlick(rng.uniform(-0.9, 0.95)).unwrap(),
        "double_hg" => {
            Phase::double_hg(rng.uniform(0.5, 0.95), rng.uniform(-0.6, -0.1), rng.uniform(0.5, 0.95)).unwrap()
        }
        other => panic!("unknown phase {other}"),
    }
}

/// What to draw for one query.
#[derive(Clone, Copy, Debug)]
pub struct Spec<'a> {
    pub phase: Option<&'a str>,
    pub light: Option<&'a str>,
    pub geometry: &'a str,
    /// Range of `H`, log-uniform.
    pub big_h: (f64, f64),
    /// Some(true): finite; Some(false): unbounded; None: either.
    pub finite: Option<bool>,
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm(a: [f64; 3]) -> [f64; 3] {
    scale(a, 1.0 / dot(a, a).sqrt())
}

/// `v = u + sqrt(1 + u^2)` without cancellation.
pub fn v_of(u: f64) -> f64 {
    if u.is_infinite() {
        return if u > 0.0 { f64::INFINITY } else { 0.0 };
    }
    let s = (1.0 + u * u).sqrt();
    if u <= 0.0 {
        1.0 / (s - u)
    } else {
        u + s
    }
}

/// Draws one query (without its reference value) following `spec`.
pub fn draw(spec: &Spec, rng: &mut Rng) -> (Ray, Medium, Light, f64, (f64, f64)) {
    let ratio = match spec.geometry {
        "far" => rng.uniform(0.1, 1.0),
        "near" => 1e-3 * rng.log_uniform(0.5, 2.0),
        "grazing" => rng.log_uniform(1e-6, 1e-4),
        g => panic!("unknown geometry {g}"),
    };
    let dist = rng.log_uniform(1.0, 30.0);
    let o = [rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)];
    let d = rng.unit();
    let mut n = cross(d, rng.unit());
    while dot(n, n) < 1e-6 {
        n = cross(d, rng.unit());
    }
    let n = norm(n);
    let h = ratio * dist;
    let along = dist * (1.0 - ratio * ratio).max(0.0).sqrt();
    let x_h = if rng.f() < 0.75 { along } else { -along };
    let lpos = add(add(o, scale(d, x_h)), scale(n, h));
    let t_min = if rng.f() < 0.75 {
        0.0
    } else {
        rng.uniform(0.0, 0.3) * dist
    };
    let finite = spec.finite.unwrap_or_else(|| rng.f() < 0.5);
    let t_max = if finite {
        t_min + rng.uniform(0.3, 3.0) * dist
    } else {
        f64::INFINITY
    };
    // H, capped where e^{-sigma_t distance} underflows
    let (h_lo, mut h_hi) = spec.big_h;
    h_hi = h_hi.min(600.0 * ratio).max(h_lo);
    let big_h = rng.log_uniform(h_lo, h_hi);
    let sigma_t = big_h / h;
    let sigma_s = sigma_t * rng.uniform(0.5, 1.0);
    let pname = spec.phase.unwrap_or_else(|| PHASES[rng.below(PHASES.len())]);
    let medium = Medium::new(sigma_s, sigma_t, phase(pname, rng)).unwrap();
    let lname = spec.light.unwrap_or_else(|| LIGHTS[rng.below(LIGHTS.len())]);
    let light = match lname {
        "point" => Light::point(lpos).unwrap(),
        kind => {
            let end = if finite { t_max } else { t_min + 3.0 * dist };
            let target = add(o, scale(d, rng.uniform(t_min, end)));
            let mut axis = norm(add(target, scale(lpos, -1.0)));
            axis = norm(add(axis, scale(rng.unit(), rng.uniform(0.0, 0.3))));
            let profile = if kind == "cos_power" {
                Profile::cos_power(rng.log_uniform(1.0, 100.0)).unwrap()
            } else {
                let inner = rng.uniform(3.0, 30.0);
                Profile::cone(inner, inner + rng.uniform(2.0, 20.0)).unwrap()
            };
            Light::spot(lpos, axis, profile).unwrap()
        }
    };
    let ray = Ray::new(o, d, t_min, t_max).unwrap();
    let v_range = (v_of((t_min - x_h) / h), v_of((t_max - x_h) / h));
    (ray, medium, light, big_h, v_range)
}

/// Draws `n` queries with non-negligible reference values.
pub fn draw_queries(spec: &Spec, n: usize, rng: &mut Rng) -> Vec<Query> {
    let mut out = Vec::with_capacity(n);
    let mut tries = 0;
    while out.len() < n {
        tries += 1;
        assert!(tries < 100 * n + 1000, "category {spec:?}: too many rejected draws");
        let (ray, medium, light, big_h, v_range) = draw(spec, rng);
        let Ok(r) = airlight(&ray, &medium, &light, &Method::Reference) else {
            continue;
        };
        if !(r.value.is_finite() && r.value > 1e-280) {
            continue;
        }
        out.push(Query {
            ray,
            medium,
            light,
            reference: r.value,
            big_h,
            v_range,
        });
    }
    out
}

/// Every category, `n` queries each, from `seed`.
pub fn categories(n: usize, seed: u64) -> Vec<Category> {
    let mut rng = Rng(seed);
    let mut out = Vec::new();
    for (thick, range) in [(false, (1e-3, 1.0)), (true, (10.0, 100.0))] {
        for p in PHASES {
            let spec = Spec {
                phase: Some(p),
                light: Some("point"),
                geometry: "far",
                big_h: range,
                finite: None,
            };
            let prefix = if thick { "thick" } else { "thin" };
            out.push(Category {
                name: format!("{prefix}-{p}"),
                group: "phase x thickness",
                description: format!("{p} phase, point light, far ray, H in [{:e}, {:e}]", range.0, range.1),
                thick,
                isotropic: p == "isotropic",
                closed_form: p == "isotropic" || p == "rayleigh" || p == "schlick",
                queries: draw_queries(&spec, n, &mut rng),
            });
        }
    }
    for l in LIGHTS {
        for g in GEOMETRIES {
            let spec = Spec {
                phase: None,
                light: Some(l),
                geometry: g,
                big_h: (1e-3, 1e2),
                finite: None,
            };
            out.push(Category {
                name: format!("{l}-{g}"),
                group: "light x geometry",
                description: format!("{l} light, {g} ray, every phase, H in [1e-3, 1e2] (capped)"),
                thick: false,
                isotropic: false,
                closed_form: false,
                queries: draw_queries(&spec, n, &mut rng),
            });
        }
    }
    for (name, finite) in [("finite", true), ("unbounded", false)] {
        let mut queries = Vec::with_capacity(n);
        for _ in 0..n {
            let g = GEOMETRIES[rng.below(3)];
            let spec = Spec {
                phase: None,
                light: None,
                geometry: g,
                big_h: (1e-3, 1e2),
                finite: Some(finite),
            };
            queries.extend(draw_queries(&spec, 1, &mut rng));
        }
        out.push(Category {
            name: name.to_string(),
            group: "segment",
            description: format!("{name} segments, every phase, light and geometry"),
            thick: false,
            isotropic: false,
            closed_form: false,
            queries,
        });
    }
    out
}
