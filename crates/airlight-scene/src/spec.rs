//! The JSON/TOML objects of conventions.md (light, medium, phase, profile,
//! colour, method), deserialised with unknown fields rejected and converted
//! into validated core types *during* deserialisation, so that a value out of
//! range is reported by the parser with its line, column and path. The
//! eval queries (conventions.md section 5) and the scene files (section 6)
//! share them.

use airlight_core::{Expansion, Light, MediumRgb, Method, Phase, Profile};
use serde::Deserialize;

/// A colour field: a number or `[r, g, b]`.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Colour {
    /// One number for all three channels.
    Grey(f64),
    /// Red, green, blue.
    Rgb([f64; 3]),
}

impl Colour {
    /// The three channels.
    pub fn rgb(self) -> [f64; 3] {
        match self {
            Colour::Grey(v) => [v; 3],
            Colour::Rgb(c) => c,
        }
    }
    /// True when written as one number (answers then give one number too).
    pub fn is_grey_number(&self) -> bool {
        matches!(self, Colour::Grey(_))
    }
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum PhaseSpec {
    Isotropic,
    Rayleigh,
    Hg { g: f64 },
    Schlick { k: f64 },
    DoubleHg { g1: f64, g2: f64, weight: f64 },
    CornetteShanks { g: f64 },
}

/// A validated phase function.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(try_from = "PhaseSpec")]
pub struct PhaseField(pub Phase);

impl TryFrom<PhaseSpec> for PhaseField {
    type Error = String;
    fn try_from(p: PhaseSpec) -> Result<Self, String> {
        let r = match p {
            PhaseSpec::Isotropic => Ok(Phase::Isotropic),
            PhaseSpec::Rayleigh => Ok(Phase::Rayleigh),
            PhaseSpec::Hg { g } => Phase::hg(g),
            PhaseSpec::Schlick { k } => Phase::schlick(k),
            PhaseSpec::DoubleHg { g1, g2, weight } => Phase::double_hg(g1, g2, weight),
            PhaseSpec::CornetteShanks { g } => Phase::cornette_shanks(g),
        };
        r.map(PhaseField).map_err(|e| e.to_string())
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MediumSpec {
    sigma_s: Colour,
    sigma_t: Colour,
    #[serde(default)]
    phase: Option<PhaseField>,
}

/// A validated medium; remembers whether its coefficients were plain numbers.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(try_from = "MediumSpec")]
pub struct MediumField {
    /// The validated medium.
    pub medium: MediumRgb,
    /// True when `sigma_s` and `sigma_t` were both plain numbers.
    pub numbers: bool,
}

impl MediumField {
    /// A command-line `--medium`: a JSON object with the fields of
    /// `[medium]` (`sigma_s`, `sigma_t`, optional `phase`); the error starts
    /// with `--medium: `.
    ///
    /// ```
    /// use airlight_scene::spec::MediumField;
    /// let m = MediumField::from_arg(r#"{"sigma_s": 0.04, "sigma_t": 0.05}"#).unwrap();
    /// assert_eq!(m.medium.sigma_t(), [0.05; 3]);
    /// assert!(MediumField::from_arg(r#"{"sigma_s": 0.1, "sigma_t": 0.05}"#).unwrap_err().starts_with("--medium: "));
    /// ```
    pub fn from_arg(s: &str) -> Result<MediumField, String> {
        serde_json::from_str::<MediumField>(s).map_err(|e| format!("--medium: {e}"))
    }
}

impl TryFrom<MediumSpec> for MediumField {
    type Error = String;
    fn try_from(m: MediumSpec) -> Result<Self, String> {
        let phase = m.phase.map(|p| p.0).unwrap_or(Phase::Isotropic);
        let medium = MediumRgb::new(m.sigma_s.rgb(), m.sigma_t.rgb(), phase).map_err(|e| e.to_string())?;
        Ok(MediumField {
            medium,
            numbers: m.sigma_s.is_grey_number() && m.sigma_t.is_grey_number(),
        })
    }
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum ProfileSpec {
    CosPower {
        exponent: f64,
    },
    Cone {
        inner_angle: f64,
        outer_angle: f64,
    },
    /// `file` (an LM-63 file) or `angles` + `candelas` (inline), times `scale`.
    Ies {
        file: Option<String>,
        angles: Option<Vec<f64>>,
        candelas: Option<Vec<f64>>,
        #[serde(default = "one")]
        scale: f64,
    },
}

fn one() -> f64 {
    1.0
}

/// An `ies` profile whose file is still to be read ([`LightField::resolve`]).
#[derive(Clone, Debug, PartialEq)]
pub struct IesFile {
    /// The path as written (relative to the scene file, or to the working
    /// directory for an eval query).
    pub file: String,
    /// The `scale` that multiplies the file's candelas.
    pub scale: f64,
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum LightSpec {
    Point {
        position: [f64; 3],
        intensity: Colour,
        volumetric_shadows: Option<bool>,
    },
    Spot {
        position: [f64; 3],
        direction: [f64; 3],
        intensity: Colour,
        profile: ProfileSpec,
        volumetric_shadows: Option<bool>,
    },
}

/// A validated light with its colour.
#[derive(Clone, Debug, Deserialize)]
#[serde(try_from = "LightSpec")]
pub struct LightField {
    /// The validated light (position, axis, profile). For an `ies` profile
    /// with a `file`, a uniform placeholder until [`LightField::resolve`].
    pub light: Light,
    /// RGB intensity, W/sr, each finite and >= 0.
    pub intensity: [f64; 3],
    /// True when the intensity was a plain number.
    pub number: bool,
    /// An `ies` file still to be read.
    pub ies_file: Option<IesFile>,
    /// Whether the light casts volumetric shadows (default true).
    pub volumetric_shadows: bool,
}

impl LightField {
    /// Reads the `ies` file of the profile, if any, relative to `dir`
    /// (`None`: the working directory), and puts its profile in the light.
    /// The error names the IES file and its line (`lamp.ies:12: ...`).
    pub fn resolve(&mut self, dir: Option<&std::path::Path>) -> Result<(), String> {
        let Some(f) = self.ies_file.take() else {
            return Ok(());
        };
        let path = match dir {
            Some(d) => d.join(&f.file),
            None => std::path::PathBuf::from(&f.file),
        };
        let name = path.display().to_string();
        let text = crate::read::text(&path).map_err(|e| format!("light.profile.file: {name}: cannot read: {e}"))?;
        let ies = crate::ies::parse(&name, &text).map_err(|e| format!("light.profile.file: {e}"))?;
        let profile = ies
            .profile(f.scale)
            .map_err(|e| format!("light.profile.file: {name}: {e}"))?;
        self.light = Light::spot(self.light.position(), self.light.axis(), profile).map_err(|e| e.to_string())?;
        Ok(())
    }
}

fn check_intensity(c: Colour) -> Result<[f64; 3], String> {
    let rgb = c.rgb();
    for v in rgb {
        if !v.is_finite() || v < 0.0 {
            return Err(format!("light.intensity: must be finite and >= 0 (got {v})"));
        }
    }
    Ok(rgb)
}

impl TryFrom<LightSpec> for LightField {
    type Error = String;
    fn try_from(l: LightSpec) -> Result<Self, String> {
        match l {
            LightSpec::Point {
                position,
                intensity,
                volumetric_shadows,
            } => Ok(LightField {
                light: Light::point(position).map_err(|e| e.to_string())?,
                intensity: check_intensity(intensity)?,
                number: intensity.is_grey_number(),
                ies_file: None,
                volumetric_shadows: volumetric_shadows.unwrap_or(true),
            }),
            LightSpec::Spot {
                position,
                direction,
                intensity,
                profile,
                volumetric_shadows,
            } => {
                let mut ies_file = None;
                let profile = match profile {
                    ProfileSpec::CosPower { exponent } => Profile::cos_power(exponent),
                    ProfileSpec::Cone {
                        inner_angle,
                        outer_angle,
                    } => Profile::cone(inner_angle, outer_angle),
                    ProfileSpec::Ies {
                        file,
                        angles,
                        candelas,
                        scale,
                    } => match (file, angles, candelas) {
                        (Some(file), None, None) => {
                            if !(scale.is_finite() && scale > 0.0) {
                                return Err(format!("light.profile.scale: must be finite and > 0 (got {scale})"));
                            }
                            ies_file = Some(IesFile { file, scale });
                            Ok(Profile::Uniform)
                        }
                        (None, Some(a), Some(c)) => Profile::tabulated(&a, &c, scale),
                        _ => {
                            return Err(
                                "light.profile: an ies profile takes either `file` or both `angles` and `candelas`"
                                    .into(),
                            )
                        }
                    },
                }
                .map_err(|e| e.to_string())?;
                Ok(LightField {
                    light: Light::spot(position, direction, profile).map_err(|e| e.to_string())?,
                    intensity: check_intensity(intensity)?,
                    number: intensity.is_grey_number(),
                    ies_file,
                    volumetric_shadows: volumetric_shadows.unwrap_or(true),
                })
            }
        }
    }
}

#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum ExpansionSpec {
    Fixed,
    Midpoint,
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum MethodObject {
    Auto {
        tolerance: Option<f64>,
    },
    Reference,
    ClosedForm,
    First {
        terms: Option<usize>,
        expansion: Option<ExpansionSpec>,
    },
    Dual {
        terms: Option<usize>,
        expansion: Option<ExpansionSpec>,
    },
    Adaptive {
        tolerance: Option<f64>,
        terms: Option<usize>,
    },
    GaussLegendre {
        nodes: Option<usize>,
    },
    RayMarch {
        steps: Option<usize>,
    },
    Equiangular {
        samples: Option<usize>,
        seed: Option<u64>,
    },
}

#[derive(Deserialize)]
#[serde(untagged)]
enum MethodSpec {
    Name(String),
    Object(MethodObject),
}

/// A method by name or as an object with parameters. A tolerance left out
/// is `None` here and filled in from the query's `tolerance` field.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(try_from = "MethodSpec")]
pub struct MethodField {
    /// The validated method, defaults filled in.
    pub method: Method,
    /// True when the object gave its own tolerance.
    pub has_tolerance: bool,
}

impl MethodField {
    /// A command-line `--method`: a name (`auto`, `dual`, ...) or a JSON
    /// method object such as `{"type": "dual", "terms": 12}`; the error
    /// starts with `--method: `.
    ///
    /// ```
    /// use airlight_core::Method;
    /// use airlight_scene::spec::MethodField;
    /// assert_eq!(MethodField::from_arg("reference").unwrap().method, Method::Reference);
    /// let m = MethodField::from_arg(r#"{"type": "gauss_legendre", "nodes": 8}"#).unwrap();
    /// assert_eq!(m.method, Method::GaussLegendre { nodes: 8 });
    /// assert!(MethodField::from_arg("magic").unwrap_err().starts_with("--method: "));
    /// ```
    pub fn from_arg(s: &str) -> Result<MethodField, String> {
        let r = if s.trim_start().starts_with('{') {
            serde_json::from_str::<MethodField>(s)
        } else {
            MethodField::deserialize(serde_json::Value::String(s.to_string()))
        };
        r.map_err(|e| format!("--method: {e}"))
    }
}

impl TryFrom<MethodSpec> for MethodField {
    type Error = String;
    fn try_from(m: MethodSpec) -> Result<Self, String> {
        let exp = |e: Option<ExpansionSpec>| match e {
            Some(ExpansionSpec::Fixed) => Expansion::Fixed,
            _ => Expansion::Midpoint,
        };
        let (method, has_tolerance) = match m {
            MethodSpec::Name(n) => (
                Method::by_name(&n).ok_or_else(|| {
                    format!(
                        "method: unknown method {n:?} (expected auto, reference, closed_form, first, dual, adaptive, gauss_legendre, ray_march or equiangular)"
                    )
                })?,
                false,
            ),
            MethodSpec::Object(o) => {
                let d = Method::DEFAULT_TOLERANCE;
                match o {
                    MethodObject::Auto { tolerance } => (Method::Auto { tolerance: tolerance.unwrap_or(d) }, tolerance.is_some()),
                    MethodObject::Reference => (Method::Reference, false),
                    MethodObject::ClosedForm => (Method::ClosedForm, false),
                    MethodObject::First { terms, expansion } => {
                        (Method::First { terms: terms.unwrap_or(8), expansion: exp(expansion) }, false)
                    }
                    MethodObject::Dual { terms, expansion } => {
                        (Method::Dual { terms: terms.unwrap_or(8), expansion: exp(expansion) }, false)
                    }
                    MethodObject::Adaptive { tolerance, terms } => {
                        (Method::Adaptive { tolerance: tolerance.unwrap_or(d), terms: terms.unwrap_or(0) }, tolerance.is_some())
                    }
                    MethodObject::GaussLegendre { nodes } => (Method::GaussLegendre { nodes: nodes.unwrap_or(16) }, false),
                    MethodObject::RayMarch { steps } => (Method::RayMarch { steps: steps.unwrap_or(256) }, false),
                    MethodObject::Equiangular { samples, seed } => {
                        (Method::Equiangular { samples: samples.unwrap_or(256), seed: seed.unwrap_or(1) }, false)
                    }
                }
            }
        };
        method.validate().map_err(|e| e.to_string())?;
        Ok(MethodField { method, has_tolerance })
    }
}
