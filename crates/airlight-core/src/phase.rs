//! Phase functions of the scattering cosine `mu`, each normalised to 1 over
//! the sphere (conventions.md section 2).
//!
//! | type | phase(mu) |
//! |---|---|
//! | isotropic | 1/(4 pi) |
//! | rayleigh | 3/(16 pi) (1 + mu^2) |
//! | hg | (1 - g^2) / (4 pi (1 + g^2 - 2 g mu)^{3/2}) |
//! | schlick | (1 - k^2) / (4 pi (1 - k mu)^2) |
//! | double_hg | w hg(g1) + (1 - w) hg(g2) |
//! | cornette_shanks | 3 (1 - g^2)(1 + mu^2) / (8 pi (2 + g^2)(1 + g^2 - 2 g mu)^{3/2}) |
//!
//! Every formula is evaluated from `1 - mu` and `1 + mu`, which the callers
//! know without cancellation (`1 - mu = 2 v^2 / (1 + v^2)` on the v side of
//! the dual formulation, for instance): `1 + g^2 - 2 g mu` is written
//! `(1 - g)^2 + 2 g (1 - mu)` for `g >= 0` and `(1 + g)^2 + 2 |g| (1 + mu)`
//! for `g < 0`: in both the two terms are non-negative, so nothing cancels
//! at the peak.
//! So the denominators keep full relative accuracy up to `|g| = 1 - 1e-15`.
//! Generic over [`Scalar`]: `f64` gives values, `Series<N>` Taylor coefficients.

use crate::error::{finite, ParamError};
use crate::math::{self, FRAC_1_4PI};
use crate::series::Scalar;

/// A phase function (conventions.md section 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Phase {
    /// `1 / (4 pi)`.
    Isotropic,
    /// `3 (1 + mu^2) / (16 pi)`.
    Rayleigh,
    /// Henyey-Greenstein ([`Phase::hg`]).
    HenyeyGreenstein {
        /// Asymmetry, in (-1, 1).
        g: f64,
    },
    /// Schlick's approximation of Henyey-Greenstein ([`Phase::schlick`]).
    Schlick {
        /// Asymmetry parameter, in (-1, 1).
        k: f64,
    },
    /// Two Henyey-Greenstein lobes ([`Phase::double_hg`]).
    DoubleHg {
        /// First lobe's asymmetry, in (-1, 1).
        g1: f64,
        /// Second lobe's asymmetry, in (-1, 1).
        g2: f64,
        /// First lobe's weight, in [0, 1].
        weight: f64,
    },
    /// Cornette-Shanks ([`Phase::cornette_shanks`]).
    CornetteShanks {
        /// Asymmetry, in (-1, 1).
        g: f64,
    },
}

fn asymmetry(field: &'static str, g: f64) -> Result<f64, ParamError> {
    let g = finite(field, g)?;
    if g.abs() < 1.0 {
        Ok(g)
    } else {
        Err(ParamError::with_value(field, "must lie in (-1, 1)", g))
    }
}

impl Phase {
    /// Henyey-Greenstein, validated: `g` in (-1, 1).
    ///
    /// ```
    /// use airlight_core::Phase;
    /// let p = Phase::hg(0.5).unwrap();
    /// let iso = Phase::Isotropic.eval(0.3);
    /// assert!((iso - 1.0 / (4.0 * std::f64::consts::PI)).abs() < 1e-17);
    /// assert!(p.eval(1.0) > p.eval(-1.0));
    /// assert!(Phase::hg(1.0).is_err());
    /// ```
    pub fn hg(g: f64) -> Result<Self, ParamError> {
        Ok(Phase::HenyeyGreenstein {
            g: asymmetry("medium.phase.g", g)?,
        })
    }
    /// Schlick's approximation of Henyey-Greenstein, `k` in (-1, 1), validated.
    pub fn schlick(k: f64) -> Result<Self, ParamError> {
        Ok(Phase::Schlick {
            k: asymmetry("medium.phase.k", k)?,
        })
    }
    /// `weight hg(g1) + (1 - weight) hg(g2)`, `g1`, `g2` in (-1, 1), `weight` in
    /// [0, 1], validated.
    pub fn double_hg(g1: f64, g2: f64, weight: f64) -> Result<Self, ParamError> {
        let g1 = asymmetry("medium.phase.g1", g1)?;
        let g2 = asymmetry("medium.phase.g2", g2)?;
        let w = finite("medium.phase.weight", weight)?;
        if !(0.0..=1.0).contains(&w) {
            return Err(ParamError::with_value("medium.phase.weight", "must lie in [0, 1]", w));
        }
        Ok(Phase::DoubleHg { g1, g2, weight: w })
    }
    /// Cornette-Shanks, `g` in (-1, 1), validated.
    pub fn cornette_shanks(g: f64) -> Result<Self, ParamError> {
        Ok(Phase::CornetteShanks {
            g: asymmetry("medium.phase.g", g)?,
        })
    }

    /// Checks the parameters of a phase built directly from the enum.
    pub fn validate(&self) -> Result<(), ParamError> {
        match *self {
            Phase::Isotropic | Phase::Rayleigh => Ok(()),
            Phase::HenyeyGreenstein { g } => Phase::hg(g).map(|_| ()),
            Phase::Schlick { k } => Phase::schlick(k).map(|_| ()),
            Phase::DoubleHg { g1, g2, weight } => Phase::double_hg(g1, g2, weight).map(|_| ()),
            Phase::CornetteShanks { g } => Phase::cornette_shanks(g).map(|_| ()),
        }
    }

    /// The JSON name of the type.
    pub fn name(&self) -> &'static str {
        match self {
            Phase::Isotropic => "isotropic",
            Phase::Rayleigh => "rayleigh",
            Phase::HenyeyGreenstein { .. } => "hg",
            Phase::Schlick { .. } => "schlick",
            Phase::DoubleHg { .. } => "double_hg",
            Phase::CornetteShanks { .. } => "cornette_shanks",
        }
    }

    /// True when the phase function is the constant 1/(4 pi).
    pub fn is_isotropic(&self) -> bool {
        match *self {
            Phase::Isotropic => true,
            Phase::HenyeyGreenstein { g } => g == 0.0,
            Phase::Schlick { k } => k == 0.0,
            Phase::DoubleHg { g1, g2, weight } => (g1 == 0.0 || weight == 0.0) && (g2 == 0.0 || weight == 1.0),
            Phase::Rayleigh | Phase::CornetteShanks { .. } => false,
        }
    }

    /// True when the phase function is Rayleigh's `3 (1 + mu^2) / (16 pi)`
    /// (also Cornette-Shanks at `g = 0`).
    pub fn is_rayleigh(&self) -> bool {
        match *self {
            Phase::Rayleigh => true,
            Phase::CornetteShanks { g } => g == 0.0,
            _ => false,
        }
    }

    /// phase(mu) in f64.
    pub fn eval(&self, mu: f64) -> f64 {
        let mu = mu.clamp(-1.0, 1.0);
        self.eval_split(1.0 - mu, 1.0 + mu)
    }

    /// phase as a function of `omm = 1 - mu` and `opm = 1 + mu` (both known
    /// to full relative accuracy by the caller), for any [`Scalar`].
    #[inline]
    pub fn eval_split<S: Scalar>(&self, omm: S, opm: S) -> S {
        match *self {
            Phase::Isotropic => S::constant(FRAC_1_4PI),
            Phase::Rayleigh => {
                // 1 + mu^2 = (omm^2 + opm^2) / 2
                (omm * omm + opm * opm) * (3.0 / (32.0 * math::PI))
            }
            Phase::HenyeyGreenstein { g } => hg_split(g, omm, opm),
            Phase::Schlick { k } => {
                // 1 - k mu = (1 - k) + k (1 - mu) = (1 + k) - k (1 + mu)
                let d = if k >= 0.0 {
                    omm * k + (1.0 - k)
                } else {
                    opm * (-k) + (1.0 + k)
                };
                (d * d).recip() * ((1.0 - k * k) * FRAC_1_4PI)
            }
            Phase::DoubleHg { g1, g2, weight } => {
                let (p1, p2) = S::pow_m3_2_pair(hg_base(g1, omm, opm), hg_base(g2, omm, opm));
                // hg_split's operations in hg_split's order: the same bits
                p1 * ((1.0 - g1 * g1) * FRAC_1_4PI) * weight + p2 * ((1.0 - g2 * g2) * FRAC_1_4PI) * (1.0 - weight)
            }
            Phase::CornetteShanks { g } => {
                let base = hg_base(g, omm, opm);
                let one_plus_mu2 = (omm * omm + opm * opm) * 0.5;
                one_plus_mu2 * base.pow_m3_2() * (3.0 * (1.0 - g * g) / (8.0 * math::PI * (2.0 + g * g)))
            }
        }
    }
}

/// `1 + g^2 - 2 g mu` as a sum of two non-negative terms.
#[inline]
fn hg_base<S: Scalar>(g: f64, omm: S, opm: S) -> S {
    if g >= 0.0 {
        // (1 - g)^2 + 2 g (1 - mu)
        omm * (2.0 * g) + (1.0 - g) * (1.0 - g)
    } else {
        // (1 + g)^2 + 2 |g| (1 + mu)
        opm * (-2.0 * g) + (1.0 + g) * (1.0 + g)
    }
}

#[inline]
fn hg_split<S: Scalar>(g: f64, omm: S, opm: S) -> S {
    hg_base(g, omm, opm).pow_m3_2() * ((1.0 - g * g) * FRAC_1_4PI)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Integral over the sphere, 2 pi Int_{-1}^{1} p(mu) dmu, by composite
    /// Gauss-Legendre on panels graded towards mu = 1 (where forward peaks are).
    fn sphere_integral(p: &Phase, moment: u32) -> f64 {
        let (x, w) = crate::quad::gauss_legendre_32();
        let mut total = 0.0;
        // panels in t = 1 -+ mu on geometric grids towards both poles
        for pole in [1.0f64, -1.0] {
            let mut hi = 1.0f64;
            while hi > 0.0 {
                let lo = if hi > 1e-13 { hi * 0.25 } else { 0.0 };
                let (c, r) = (0.5 * (hi + lo), 0.5 * (hi - lo));
                for i in 0..32 {
                    let t = c + r * x[i]; // distance from the pole
                    let mu = pole * (1.0 - t);
                    let (omm, opm) = if pole > 0.0 { (t, 2.0 - t) } else { (2.0 - t, t) };
                    total += w[i] * r * p.eval_split(omm, opm) * mu.powi(moment as i32);
                }
                hi = lo;
            }
        }
        2.0 * math::PI * total
    }

    fn any_phase() -> impl Strategy<Value = Phase> {
        let g = -0.99f64..0.99;
        prop_oneof![
            Just(Phase::Isotropic),
            Just(Phase::Rayleigh),
            g.clone().prop_map(|g| Phase::HenyeyGreenstein { g }),
            g.clone().prop_map(|k| Phase::Schlick { k }),
            (g.clone(), g.clone(), 0.0f64..1.0).prop_map(|(g1, g2, weight)| Phase::DoubleHg { g1, g2, weight }),
            g.prop_map(|g| Phase::CornetteShanks { g }),
        ]
    }

    proptest! {
        #[test]
        fn every_phase_integrates_to_one(p in any_phase()) {
            let i = sphere_integral(&p, 0);
            prop_assert!((i - 1.0).abs() < 1e-12, "{p:?}: {i}");
        }

        #[test]
        fn hg_mean_cosine_is_g(g in -0.995f64..0.995) {
            let m = sphere_integral(&Phase::HenyeyGreenstein { g }, 1);
            prop_assert!((m - g).abs() < 1e-12, "g={g}: {m}");
        }
    }

    #[test]
    fn edge_asymmetries_integrate_to_one() {
        for g in [0.999, -0.999, 0.9999] {
            let i = sphere_integral(&Phase::HenyeyGreenstein { g }, 0);
            assert!((i - 1.0).abs() < 1e-12, "g={g}: {i}");
        }
    }

    #[test]
    fn validation_names_the_field() {
        assert_eq!(Phase::hg(1.0).unwrap_err().field, "medium.phase.g");
        assert_eq!(Phase::schlick(f64::NAN).unwrap_err().field, "medium.phase.k");
        assert_eq!(
            Phase::double_hg(0.5, 0.2, 1.5).unwrap_err().field,
            "medium.phase.weight"
        );
        assert!(Phase::double_hg(0.5, -0.99, 0.0).is_ok());
    }

    #[test]
    fn split_form_matches_textbook_form() {
        let g = 0.8;
        for mu in [-1.0, -0.3, 0.0, 0.5, 0.99, 1.0] {
            let textbook = (1.0 - g * g) * FRAC_1_4PI / (1.0 + g * g - 2.0 * g * mu).powf(1.5);
            let ours = Phase::HenyeyGreenstein { g }.eval(mu);
            assert!((ours - textbook).abs() <= 1e-14 * textbook);
        }
    }
}
