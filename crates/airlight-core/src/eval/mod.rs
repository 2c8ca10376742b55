//! The evaluators: one API, selectable by name ([`Method`]).
//!
//! Every evaluator returns the air-light of conventions.md section 1 for a
//! light of unit intensity (the intensity, a colour, multiplies outside).
//!
//! | method | what it is |
//! |---|---|
//! | `reference` | adaptive Gauss-Kronrod on the direct t-integral (f64 truth) |
//! | `closed_form` | point light, isotropic, Rayleigh or Schlick phase: two complex Ei terms (Rayleigh: `E_1` to `E_3` at each end; Schlick: `E_1`, `E_2` at `H (v + i s)`), exact |
//! | `first` | the paper's first reformulation: Taylor in v over the whole domain |
//! | `dual` | the paper's combined formulation: v before the foot, w after |
//! | `adaptive` | beyond the paper: kink splits, error-driven subdivision, midpoint Taylor per piece |
//! | `gauss_legendre` | n-node Gauss-Legendre on each half of the dual domain |
//! | `ray_march` | midpoint rule along t |
//! | `equiangular` | Monte Carlo with Kulla-Fajardo equiangular sampling |
//! | `auto` | the cheapest of the above that meets a tolerance |

pub mod adaptive;
pub mod auto;
pub(crate) mod bound;
pub mod closed_form;
pub(crate) mod cut;
pub mod dual;
pub mod equiangular;
pub mod first;
pub mod gauss_legendre;
mod prepared;
pub(crate) mod product;
pub mod ray_march;
pub mod reference;
pub(crate) mod taylor;

pub use prepared::{Prepared, PreparedRgb};

use crate::error::{EvalError, ParamError};
use crate::light::Light;
use crate::medium::{Medium, MediumRgb, Ray};

/// Where the paper's Taylor series is expanded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expansion {
    /// At the foot of the perpendicular (`v = 1`, `w = -1`).
    Fixed,
    /// At the midpoint of each integration domain.
    Midpoint,
}

/// An evaluator and its parameters (conventions.md section 5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// The cheapest evaluator that meets the tolerance ([`auto`]).
    Auto {
        /// Relative tolerance, in (0, 1).
        tolerance: f64,
    },
    /// Adaptive Gauss-Kronrod on the direct integral, the f64 truth ([`reference`](mod@reference)).
    Reference,
    /// Exact for a point light in an isotropic, a Rayleigh or a Schlick medium ([`closed_form`]).
    ClosedForm,
    /// The paper's first reformulation ([`first`]).
    First {
        /// Taylor terms, 1 to [`MAX_TERMS`].
        terms: usize,
        /// Where the series is expanded.
        expansion: Expansion,
    },
    /// The paper's dual formulation ([`dual`]).
    Dual {
        /// Taylor terms per half, 1 to [`MAX_TERMS`].
        terms: usize,
        /// Where the series are expanded.
        expansion: Expansion,
    },
    /// Kink splits, error-driven subdivision, Taylor per piece ([`adaptive`]).
    Adaptive {
        /// Relative tolerance, in (0, 1).
        tolerance: f64,
        /// Taylor terms per piece, 2 to [`MAX_TERMS`], or 0: chosen from the tolerance.
        terms: usize,
    },
    /// Gauss-Legendre on each half of the dual domain ([`gauss_legendre`]).
    GaussLegendre {
        /// Nodes per half, 1 to [`MAX_NODES`].
        nodes: usize,
    },
    /// The midpoint rule along `t` ([`ray_march`]).
    RayMarch {
        /// Steps, 1 to 2^24.
        steps: usize,
    },
    /// Monte Carlo with equiangular sampling ([`equiangular`]).
    Equiangular {
        /// Samples, 1 to 2^24.
        samples: usize,
        /// Seed of the sample sequence.
        seed: u64,
    },
}

/// The most Taylor terms any series method accepts.
pub const MAX_TERMS: usize = 32;
/// The most nodes `gauss_legendre` accepts on each half.
pub const MAX_NODES: usize = 256;

/// Checks a relative tolerance: it must lie in the open interval (0, 1)
/// (conventions.md sections 5 and 6). `field` names it in the error.
pub fn check_tolerance(field: &'static str, tolerance: f64) -> Result<f64, ParamError> {
    if tolerance.is_finite() && tolerance > 0.0 && tolerance < 1.0 {
        Ok(tolerance)
    } else {
        Err(ParamError::with_value(field, "must lie in (0, 1)", tolerance))
    }
}

impl Method {
    /// The relative tolerance of an eval query that gives none, and of a
    /// method named without parameters (conventions.md section 5: `1e-6`).
    /// Scenes default to [`RenderSettings::DEFAULT_TOLERANCE`](crate::scene::RenderSettings::DEFAULT_TOLERANCE).
    pub const DEFAULT_TOLERANCE: f64 = 1e-6;

    /// The method's relative tolerance, for the methods that take one (`auto`, `adaptive`).
    pub fn tolerance(&self) -> Option<f64> {
        match *self {
            Method::Auto { tolerance } | Method::Adaptive { tolerance, .. } => Some(tolerance),
            _ => None,
        }
    }

    /// The method's name in the query format (`auto`, `reference`, ...).
    pub fn name(&self) -> &'static str {
        match self {
            Method::Auto { .. } => "auto",
            Method::Reference => "reference",
            Method::ClosedForm => "closed_form",
            Method::First { .. } => "first",
            Method::Dual { .. } => "dual",
            Method::Adaptive { .. } => "adaptive",
            Method::GaussLegendre { .. } => "gauss_legendre",
            Method::RayMarch { .. } => "ray_march",
            Method::Equiangular { .. } => "equiangular",
        }
    }

    /// The method with its default parameters, by name (`None` for an
    /// unknown name).
    ///
    /// ```
    /// use airlight_core::Method;
    /// assert_eq!(Method::by_name("gauss_legendre"), Some(Method::GaussLegendre { nodes: 16 }));
    /// assert_eq!(Method::by_name("auto").unwrap().name(), "auto");
    /// assert!(Method::by_name("simpson").is_none());
    /// assert!(Method::Auto { tolerance: 2.0 }.validate().is_err());
    /// ```
    pub fn by_name(name: &str) -> Option<Method> {
        Some(match name {
            "auto" => Method::Auto {
                tolerance: Self::DEFAULT_TOLERANCE,
            },
            "reference" => Method::Reference,
            "closed_form" => Method::ClosedForm,
            "first" => Method::First {
                terms: 8,
                expansion: Expansion::Midpoint,
            },
            "dual" => Method::Dual {
                terms: 8,
                expansion: Expansion::Midpoint,
            },
            "adaptive" => Method::Adaptive {
                tolerance: Self::DEFAULT_TOLERANCE,
                terms: 0,
            },
            "gauss_legendre" => Method::GaussLegendre { nodes: 16 },
            "ray_march" => Method::RayMarch { steps: 256 },
            "equiangular" => Method::Equiangular { samples: 256, seed: 1 },
            _ => return None,
        })
    }

    /// The same method with its tolerance replaced (methods without one are unchanged).
    pub fn with_tolerance(self, tolerance: f64) -> Method {
        match self {
            Method::Auto { .. } => Method::Auto { tolerance },
            Method::Adaptive { terms, .. } => Method::Adaptive { tolerance, terms },
            m => m,
        }
    }

    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), ParamError> {
        let tol = |t: f64| check_tolerance("tolerance", t).map(|_| ());
        match *self {
            Method::Auto { tolerance } => tol(tolerance),
            Method::Adaptive { tolerance, terms } => {
                tol(tolerance)?;
                if terms != 0 && !(2..=MAX_TERMS).contains(&terms) {
                    return Err(ParamError::with_value(
                        "method.terms",
                        "must lie in 2..=32 (0: chosen from the tolerance)",
                        terms as f64,
                    ));
                }
                Ok(())
            }
            Method::First { terms, .. } | Method::Dual { terms, .. } => {
                if (1..=MAX_TERMS).contains(&terms) {
                    Ok(())
                } else {
                    Err(ParamError::with_value(
                        "method.terms",
                        "must lie in 1..=32",
                        terms as f64,
                    ))
                }
            }
            Method::GaussLegendre { nodes } => {
                if (1..=MAX_NODES).contains(&nodes) {
                    Ok(())
                } else {
                    Err(ParamError::with_value(
                        "method.nodes",
                        "must lie in 1..=256",
                        nodes as f64,
                    ))
                }
            }
            Method::RayMarch { steps } => {
                if (1..=1 << 24).contains(&steps) {
                    Ok(())
                } else {
                    Err(ParamError::with_value(
                        "method.steps",
                        "must lie in 1..=16777216",
                        steps as f64,
                    ))
                }
            }
            Method::Equiangular { samples, .. } => {
                if (1..=1 << 24).contains(&samples) {
                    Ok(())
                } else {
                    Err(ParamError::with_value(
                        "method.samples",
                        "must lie in 1..=16777216",
                        samples as f64,
                    ))
                }
            }
            Method::Reference | Method::ClosedForm => Ok(()),
        }
    }
}

/// What an evaluation spent, counted in three units that are kept apart.
///
/// The `work` number of an `airlight eval` answer is [`Work::total`]:
/// pieces for the series methods, integrand evaluations for the
/// quadratures, ray march and Monte Carlo, complex Ei evaluations for the
/// closed form (and their sum for `auto` when it falls back from the
/// adaptive pieces to the reference quadrature).
///
/// ```
/// use airlight_core::{airlight, Light, Medium, Method, Phase, Ray};
/// let ray = Ray::new([0.0; 3], [0.0, 0.0, 1.0], 0.0, 10.0).unwrap();
/// let medium = Medium::new(0.1, 0.1, Phase::Isotropic).unwrap();
/// let light = Light::point([1.0, 0.0, 5.0]).unwrap();
/// let e = airlight(&ray, &medium, &light, &Method::GaussLegendre { nodes: 16 }).unwrap();
/// assert_eq!((e.work.evaluations, e.work.pieces, e.work.total()), (32, 0, 32));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct Work {
    /// Pieces of the domain each integrated as one unit: a truncated Taylor
    /// series against closed-form moments (`first`: 1, `dual`: 2, `adaptive`:
    /// one per piece), or, in `auto`'s hybrid mode, one Gauss-Kronrod 7-15
    /// panel on a gentle piece.
    pub pieces: u32,
    /// Evaluations of the integrand: quadrature nodes (`reference`: 15 per
    /// Gauss-Kronrod panel, `gauss_legendre`: `2 nodes`), `ray_march` steps,
    /// `equiangular` samples.
    pub evaluations: u32,
    /// Complex exponential-integral evaluations (`closed_form`: 2).
    pub ei_evaluations: u32,
}

impl Work {
    /// No work: a degenerate configuration answered without integrating.
    pub const NONE: Work = Work {
        pieces: 0,
        evaluations: 0,
        ei_evaluations: 0,
    };
    pub(crate) const fn pieces(n: u32) -> Work {
        Work {
            pieces: n,
            ..Work::NONE
        }
    }
    pub(crate) const fn evaluations(n: u32) -> Work {
        Work {
            evaluations: n,
            ..Work::NONE
        }
    }
    pub(crate) const fn ei(n: u32) -> Work {
        Work {
            ei_evaluations: n,
            ..Work::NONE
        }
    }
    /// The sum of the three counts (saturating): the single `work` number of
    /// the CLI's answers.
    pub fn total(&self) -> u32 {
        self.pieces
            .saturating_add(self.evaluations)
            .saturating_add(self.ei_evaluations)
    }
}

impl core::ops::Add for Work {
    type Output = Work;
    fn add(self, o: Work) -> Work {
        Work {
            pieces: self.pieces.saturating_add(o.pieces),
            evaluations: self.evaluations.saturating_add(o.evaluations),
            ei_evaluations: self.ei_evaluations.saturating_add(o.ei_evaluations),
        }
    }
}

/// An air-light value and how it was obtained.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The air-light for unit intensity (1/length^2 times length: the
    /// radiance of conventions.md section 1 per unit intensity).
    pub value: f64,
    /// The evaluator that produced it, with its parameters: for `auto`, the
    /// one it chose ([`Method::ClosedForm`], [`Method::Reference`] when it fell
    /// back, or `Method::Auto` itself for its hybrid adaptive pieces); for
    /// `adaptive` with `terms: 0`, the number of terms it chose. Its
    /// [`Method::name`] is the `method` of the CLI's answers.
    pub method: Method,
    /// What it spent ([`Work`]).
    pub work: Work,
    /// The method's own estimate of its absolute error (0 where it has none).
    pub error_estimate: f64,
}

impl Estimate {
    pub(crate) fn new(value: f64, method: Method, work: Work, error_estimate: f64) -> Self {
        Estimate {
            value,
            method,
            work,
            error_estimate,
        }
    }
}

/// The air-light of one channel for a light of unit intensity.
///
/// ```
/// use airlight_core::{airlight, Light, Medium, Method, Phase, Ray};
/// let ray = Ray::new([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.0, f64::INFINITY).unwrap();
/// let medium = Medium::new(0.05, 0.1, Phase::Isotropic).unwrap();
/// let light = Light::point([1.0, 0.0, 5.0]).unwrap();
/// let exact = airlight(&ray, &medium, &light, &Method::ClosedForm).unwrap().value;
/// let auto = airlight(&ray, &medium, &light, &Method::Auto { tolerance: 1e-9 }).unwrap().value;
/// assert!((auto - exact).abs() <= 1e-9 * exact);
/// ```
pub fn airlight(ray: &Ray, medium: &Medium, light: &Light, method: &Method) -> Result<Estimate, EvalError> {
    // = Prepared::new(medium, light, method)?.airlight(ray), without copying the light
    prepared::check(medium, light, method)?;
    let closed = prepared::closed_kind(*method, light, medium);
    prepared::evaluate_ray(ray, medium, light, *method, None, closed)
}

/// Never NaN, infinite or negative: a series method whose truncation gave a
/// tiny negative number answers 0.
pub(crate) fn clean(v: f64) -> f64 {
    if v > 0.0 {
        v
    } else {
        0.0
    }
}

/// The RGB air-light of a light with an RGB intensity. A grey medium is
/// integrated once for all three channels; `auto` on a coloured medium
/// evaluates the channels together, sharing what does not depend on the
/// coefficients (the frame's geometry, the kink split, the plain Gauss
/// pieces' bound parts and node values), each channel's value bit for bit
/// the one [`airlight`] gives on [`MediumRgb::channel`].
///
/// ```
/// use airlight_core::{airlight, airlight_rgb, Light, Medium, MediumRgb, Method, Phase, Ray};
/// let ray = Ray::new([0.0; 3], [0.0, 0.0, 1.0], 0.0, 10.0).unwrap();
/// let rgb = MediumRgb::grey(0.1, 0.2, Phase::Rayleigh).unwrap();
/// let light = Light::point([1.0, 0.0, 5.0]).unwrap();
/// let m = Method::Auto { tolerance: 1e-6 };
/// let l = airlight_rgb(&ray, &rgb, &light, [1.0, 2.0, 0.0], &m).unwrap();
/// let one = airlight(&ray, &rgb.channel(0), &light, &m).unwrap().value;
/// assert_eq!(l, [one, 2.0 * one, 0.0]);
/// ```
pub fn airlight_rgb(
    ray: &Ray,
    medium: &MediumRgb,
    light: &Light,
    intensity: [f64; 3],
    method: &Method,
) -> Result<[f64; 3], EvalError> {
    // = PreparedRgb::new(..)?.airlight(ray) (its channels differ only in the
    // coefficients, which the check does not look at), without the copies
    let c0 = medium.channel(0);
    prepared::check(&c0, light, method)?;
    let closed = prepared::closed_kind(*method, light, &c0);
    if matches!(method, Method::Auto { .. }) {
        return prepared::evaluate_ray_rgb(ray, medium, light, intensity, *method, None, closed);
    }
    let i = intensity;
    if medium.is_grey() {
        let e = prepared::evaluate_ray(ray, &c0, light, *method, None, closed)?;
        return Ok([e.value * i[0], e.value * i[1], e.value * i[2]]);
    }
    let mut out = [0.0; 3];
    for c in 0..3 {
        if i[c] != 0.0 {
            out[c] = prepared::evaluate_ray(ray, &medium.channel(c), light, *method, None, closed)?.value * i[c];
        }
    }
    Ok(out)
}
