//! The evaluators: one API, selectable by name ([`Method`]).
//!
//! Every evaluator returns the air-light of conventions.md section 1 for a
//! light of unit intensity (the intensity, a colour, multiplies outside).
//!
//! | method | what it is |
//! |---|---|
//! | `reference` | adaptive Gauss-Kronrod on the direct t-integral (f64 truth) |
//! | `closed_form` | isotropic light and phase: two complex Ei terms, exact |
//! | `first` | the paper's first reformulation: Taylor in v over the whole domain |
//! | `dual` | the paper's combined formulation: v before the foot, w after |
//! | `adaptive` | beyond the paper: kink splits, error-driven subdivision, midpoint Taylor per piece |
//! | `gauss_legendre` | n-node Gauss-Legendre on each half of the dual domain |
//! | `ray_march` | midpoint rule along t |
//! | `equiangular` | Monte Carlo with Kulla-Fajardo equiangular sampling |
//! | `auto` | the cheapest of the above that meets a tolerance |

pub mod adaptive;
pub mod auto;
pub mod closed_form;
pub mod equiangular;
pub mod gauss_legendre;
pub mod ray_march;
pub mod reference;
pub mod taylor;

use crate::error::{EvalError, ParamError};
use crate::frame::Geometry;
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
    Auto { tolerance: f64 },
    Reference,
    ClosedForm,
    First { terms: usize, expansion: Expansion },
    Dual { terms: usize, expansion: Expansion },
    Adaptive { tolerance: f64, terms: usize },
    GaussLegendre { nodes: usize },
    RayMarch { steps: usize },
    Equiangular { samples: usize, seed: u64 },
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

    /// The method with its default parameters, by name.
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

/// An air-light value and how it was obtained.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The air-light for unit intensity.
    pub value: f64,
    /// The evaluator that produced it (for `auto`, the one it chose).
    pub method: &'static str,
    /// Pieces (series methods), nodes, steps or samples used.
    pub work: u32,
    /// The method's own estimate of its absolute error (0 where it has none).
    pub error_estimate: f64,
}

impl Estimate {
    pub(crate) fn new(value: f64, method: &'static str, work: u32, error_estimate: f64) -> Self {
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
    method.validate()?;
    if *method == Method::ClosedForm
        && !(matches!(light.profile, crate::light::Profile::Uniform) && medium.phase.is_isotropic())
    {
        return Err(EvalError::Unsupported {
            method: "closed_form",
            reason: "exact only for a point light in an isotropic medium; use auto or adaptive",
        });
    }
    let geom = Geometry::new(ray, medium, light)?;
    let frame = match geom {
        Geometry::Zero => return Ok(Estimate::new(0.0, method.name(), 0, 0.0)),
        Geometry::OnLine(l) => return Ok(Estimate::new(l.value(), method.name(), 0, 0.0)),
        Geometry::Frame(f) => f,
    };
    let est = match *method {
        Method::Reference => reference::evaluate(&frame),
        Method::ClosedForm => closed_form::evaluate(&frame)?,
        Method::First { terms, expansion } => taylor::first(&frame, terms, expansion)?,
        Method::Dual { terms, expansion } => taylor::dual(&frame, terms, expansion)?,
        Method::Adaptive { tolerance, terms } => adaptive::evaluate(&frame, tolerance, terms),
        Method::GaussLegendre { nodes } => gauss_legendre::evaluate(&frame, nodes),
        Method::RayMarch { steps } => ray_march::evaluate(&frame, steps),
        Method::Equiangular { samples, seed } => equiangular::evaluate(&frame, ray, light, samples, seed),
        Method::Auto { tolerance } => auto::evaluate(&frame, tolerance),
    };
    Ok(Estimate {
        value: clean(est.value),
        ..est
    })
}

/// Never NaN, infinite or negative: a series method whose truncation gave a
/// tiny negative number answers 0.
fn clean(v: f64) -> f64 {
    if v > 0.0 {
        v
    } else {
        0.0
    }
}

/// The RGB air-light of a light with an RGB intensity. A grey medium is
/// integrated once for all three channels.
pub fn airlight_rgb(
    ray: &Ray,
    medium: &MediumRgb,
    light: &Light,
    intensity: [f64; 3],
    method: &Method,
) -> Result<[f64; 3], EvalError> {
    if medium.is_grey() {
        let e = airlight(ray, &medium.channel(0), light, method)?;
        return Ok([e.value * intensity[0], e.value * intensity[1], e.value * intensity[2]]);
    }
    let mut out = [0.0; 3];
    for c in 0..3 {
        if intensity[c] != 0.0 {
            out[c] = airlight(ray, &medium.channel(c), light, method)?.value * intensity[c];
        }
    }
    Ok(out)
}

/// Unused-but-public helper so that callers can check a medium without evaluating.
pub fn check(medium: &Medium) -> Result<(), ParamError> {
    Medium::new(medium.sigma_s, medium.sigma_t, medium.phase).map(|_| ())
}
