//! `auto` on a coloured (RGB) medium evaluates the three channels together
//! (eval/prepared.rs `evaluate_ray_rgb`: one frame's geometry, one kink split,
//! the plain Gauss pieces' bounds and profile x phase values shared). Its
//! contract, tested on random queries: every channel is bit for bit what the
//! channel gets alone (`airlight` on `MediumRgb::channel(c)`), through the
//! one-shot `airlight_rgb` and through `PreparedRgb`; and every channel is
//! within the tolerance of `reference` on that channel.

#![allow(clippy::needless_range_loop)]

use airlight_core::{airlight, airlight_rgb, Light, MediumRgb, Method, Phase, PreparedRgb, Profile, Ray};

/// A small deterministic generator (SplitMix64), uniform in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
    fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [self.range(-1.0, 1.0), self.range(-1.0, 1.0), self.range(-1.0, 1.0)];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if n > 0.1 && n <= 1.0 {
                return [v[0] / n, v[1] / n, v[2] / n];
            }
        }
    }
}

struct Query {
    ray: Ray,
    medium: MediumRgb,
    light: Light,
    intensity: [f64; 3],
}

/// Random queries: spotlights (cone falloff, integer and non-integer
/// `cos^e`) and point lights in anisotropic media, channels whose
/// extinction differs by up to 10x (so that a channel's `H` may be above 1
/// and another's below: different form orders and node counts), thin to
/// thick media (a thick channel's cut sends the query to the per-channel
/// path), bounded and unbounded rays, a zero intensity now and then.
fn query(rng: &mut Rng) -> Query {
    let phase = match (rng.next() * 5.0) as usize {
        0 => Phase::Rayleigh,
        1 => Phase::HenyeyGreenstein {
            g: rng.range(-0.9, 0.95),
        },
        2 => Phase::HenyeyGreenstein { g: 0.55 },
        3 => Phase::Schlick {
            k: rng.range(-0.8, 0.8),
        },
        _ => Phase::Isotropic,
    };
    let base = 10f64.powf(rng.range(-3.0, 0.5));
    let mut sigma_t = [0.0; 3];
    let mut sigma_s = [0.0; 3];
    for c in 0..3 {
        sigma_t[c] = base * 10f64.powf(rng.range(0.0, 1.0));
        sigma_s[c] = sigma_t[c] * rng.range(0.2, 1.0);
    }
    let medium = MediumRgb::new(sigma_s, sigma_t, phase).unwrap();
    let pos = [rng.range(-5.0, 5.0), rng.range(0.5, 8.0), rng.range(-5.0, 10.0)];
    let light = match (rng.next() * 4.0) as usize {
        0 => Light::point(pos).unwrap(),
        1 => {
            let inner = rng.range(2.0, 30.0);
            let outer = inner + rng.range(1.0, 20.0);
            Light::spot(pos, rng.unit(), Profile::cone(inner, outer).unwrap()).unwrap()
        }
        2 => Light::spot(pos, rng.unit(), Profile::cos_power(8.0).unwrap()).unwrap(),
        _ => Light::spot(pos, rng.unit(), Profile::cos_power(rng.range(0.5, 20.0)).unwrap()).unwrap(),
    };
    let t_max = if rng.next() < 0.3 {
        f64::INFINITY
    } else {
        rng.range(1.0, 40.0)
    };
    let origin = [rng.range(-3.0, 3.0), rng.range(0.0, 4.0), rng.range(-12.0, 0.0)];
    let ray = Ray::new(origin, rng.unit(), rng.range(0.0, 0.5), t_max).unwrap();
    let mut intensity = [rng.range(1.0, 900.0), rng.range(1.0, 900.0), rng.range(1.0, 900.0)];
    if rng.next() < 0.15 {
        intensity[(rng.next() * 3.0) as usize] = 0.0;
    }
    Query {
        ray,
        medium,
        light,
        intensity,
    }
}

#[test]
fn channels_together_are_the_channels_alone_bit_for_bit() {
    let mut rng = Rng(0x5EED_0010);
    let mut compared = 0;
    for _ in 0..3000 {
        let q = query(&mut rng);
        for tol in [1e-2, 1e-3, 1e-6] {
            let m = Method::Auto { tolerance: tol };
            let together = match airlight_rgb(&q.ray, &q.medium, &q.light, q.intensity, &m) {
                Ok(v) => v,
                Err(_) => continue, // light on the segment: refused either way
            };
            let prepared = PreparedRgb::new(&q.medium, &q.light, q.intensity, &m).unwrap();
            assert_eq!(prepared.airlight(&q.ray).unwrap(), together);
            for c in 0..3 {
                let alone = if q.intensity[c] == 0.0 {
                    0.0
                } else {
                    airlight(&q.ray, &q.medium.channel(c), &q.light, &m).unwrap().value * q.intensity[c]
                };
                assert_eq!(
                    together[c].to_bits(),
                    alone.to_bits(),
                    "channel {c} tol {tol}: {} vs {alone}",
                    together[c]
                );
                compared += 1;
            }
        }
    }
    assert!(compared > 20_000, "{compared}");
}

#[test]
fn every_channel_within_tolerance_of_reference() {
    let mut rng = Rng(0xC010_5EED);
    let mut checked = 0;
    for _ in 0..400 {
        let q = query(&mut rng);
        for tol in [1e-2, 1e-4] {
            let m = Method::Auto { tolerance: tol };
            let Ok(v) = airlight_rgb(&q.ray, &q.medium, &q.light, q.intensity, &m) else {
                continue;
            };
            for c in 0..3 {
                let r = airlight(&q.ray, &q.medium.channel(c), &q.light, &Method::Reference)
                    .unwrap()
                    .value
                    * q.intensity[c];
                assert!(
                    (v[c] - r).abs() <= tol * r + 1e-300,
                    "channel {c} tol {tol}: auto {} reference {r} (rel {:e}); {:?} {:?} {:?}",
                    v[c],
                    ((v[c] - r) / r).abs(),
                    q.ray,
                    q.medium,
                    q.light
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 2000, "{checked}");
}
