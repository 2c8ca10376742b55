//! Light emission profiles (conventions.md section 3).
//!
//! `I(cos_l) = intensity * profile(cos_l)`, with `cos_l` the cosine between
//! the light's unit axis and the direction to the lit point.
//!
//! | profile | value | kinks (non-analytic cosines) |
//! |---|---|---|
//! | uniform (point light) | 1 | none |
//! | cos_power, e > 0 | max(cos_l, 0)^e | cos_l = 0 (unless e is an even integer... it is clamped, so always) |
//! | cone (glTF KHR_lights_punctual) | s^2, s = clamp((cos_l - cos a_o)/(cos a_i - cos a_o), 0, 1) | cos_l = cos a_o, cos_l = cos a_i |
//! | tabulated (IES / LM-63, [`Table`]) | monotone cubic Hermite in cos_l through the knots, 0 outside | every knot's cosine in (-1, 1) |
//!
//! The evaluators split their domain at the kinks and classify each piece by
//! its regime ([`Regime`]); inside one regime the profile is analytic and is
//! written once, generic over [`Scalar`].

use crate::error::{finite, ParamError};
use crate::math::{self, Vec3};
use crate::series::Scalar;

/// The angular emission profile of a light.
// `Tabulated` holds its table inline (no allocation, `Copy`): see MAX_KNOTS.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile {
    /// A point light: the same intensity in every direction.
    Uniform,
    /// `max(cos_l, 0)^exponent`, `exponent > 0` (built by [`Profile::cos_power`]).
    CosPower {
        /// The exponent `e > 0`.
        exponent: f64,
    },
    /// glTF cone (built by [`Profile::cone`], which caches its cosines).
    Cone(Cone),
    /// A tabulated profile (IES), built by [`Profile::tabulated`].
    Tabulated(Table),
}

/// The most knots a [`Table`] holds (after dropping the inner knots of zero
/// runs, which carry no information). The table is stored inline, so that
/// [`Profile`] and [`Light`] stay `Copy` and the evaluation path allocates
/// nothing; a [`Profile`] is about `24 MAX_KNOTS` bytes.
pub const MAX_KNOTS: usize = 64;

/// A tabulated, axially symmetric profile (an IES / LM-63 photometric table
/// averaged over its horizontal angles; conventions.md section 3).
///
/// Knots `(theta_k, I_k)`: vertical angles in degrees, `0 <= theta_k <= 180`
/// increasing, measured from the light's axis (IES: from nadir, with the axis
/// pointing down), and intensities `I_k = scale * value_k >= 0`. Between knots
/// the profile is the monotone cubic Hermite interpolant of Fritsch and Carlson
/// **in `c = cos(theta)`**, so on each interval it is a cubic polynomial in
/// `cos_l`, which the series arithmetic expands exactly:
///
/// ```text
/// I(c) = y_i + m_i t + A_i t^2 + B_i t^3,   t = c - c_i,  c in [c_i, c_{i+1}],
/// A_i = (3 d_i - 2 m_i - m_{i+1})/h_i,  B_i = (m_i + m_{i+1} - 2 d_i)/h_i^2,
/// h_i = c_{i+1} - c_i,  d_i = (y_{i+1} - y_i)/h_i,
/// ```
///
/// knots sorted by increasing `c`. Slopes: the three-point (parabolic)
/// derivative `m_i = (h_i d_{i-1} + h_{i-1} d_i)/(h_{i-1} + h_i)` (exact for a
/// quadratic in `c`), set to 0 where `d_{i-1} d_i <= 0` (a local extremum or a
/// flat neighbour), and scaled by `3/sqrt(a^2 + b^2)` on an interval where
/// `a^2 + b^2 > 9` (`a = m_i/d_i`, `b = m_{i+1}/d_i`): Fritsch and Carlson's
/// sufficient condition for a monotone interval. End slopes: the one-sided
/// three-point formula, limited the same way (pchip's). So the interpolant is
/// monotone wherever the data are, stays within `[min, max]` of the two knot
/// values on each interval (hence `>= 0`), is `C^1`, and an interval between
/// two zero knots is identically zero ([`Regime::Dark`]).
///
/// Outside `[theta_0, theta_last]` the profile is 0 (so a table ending at 90
/// degrees is dark behind the light), except that a table starting at 0
/// (ending at 180) covers `cos_l = 1` (`-1`) itself.
///
/// Kinks: every knot strictly inside `(-1, 1)` in `c` (the third derivative
/// jumps there; at a table's end the value may jump to 0), except knots
/// inside a zero run.
///
/// ```
/// use airlight_core::Profile;
/// let p = Profile::tabulated(&[0.0, 30.0, 60.0, 90.0], &[100.0, 80.0, 20.0, 0.0], 0.01).unwrap();
/// assert!((p.eval(1.0) - 1.0).abs() < 1e-15);
/// assert!((p.eval(60f64.to_radians().cos()) - 0.2).abs() < 1e-15);
/// assert_eq!(p.eval(-0.5), 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table {
    n: usize,
    /// Knot cosines, increasing.
    c: [f64; MAX_KNOTS],
    /// Values at the knots (scale applied).
    y: [f64; MAX_KNOTS],
    /// Slopes `dI/dc` at the knots.
    m: [f64; MAX_KNOTS],
    /// The table reaches 180 degrees: `c < c_0` by rounding is still interval 0.
    open_lo: bool,
    /// The table starts at 0 degrees: `c > c_last` by rounding is the last interval.
    open_hi: bool,
}

impl Table {
    /// Number of knots.
    pub fn len(&self) -> usize {
        self.n
    }
    /// Never empty (at least two knots); for clippy's `len` convention.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
    /// The knot cosines, increasing (vertical angles decreasing).
    pub fn cosines(&self) -> &[f64] {
        &self.c[..self.n]
    }
    /// The values at the knots (the scale applied), in the order of [`Self::cosines`].
    pub fn values(&self) -> &[f64] {
        &self.y[..self.n]
    }
    /// The Fritsch-Carlson slopes `dI/dcos` at the knots.
    pub fn slopes(&self) -> &[f64] {
        &self.m[..self.n]
    }

    fn build(angles_deg: &[f64], values: &[f64], scale: f64) -> Result<Table, ParamError> {
        const FA: &str = "light.profile.angles";
        const FV: &str = "light.profile.values";
        let scale = finite("light.profile.scale", scale)?;
        if !(scale > 0.0) {
            return Err(ParamError::with_value("light.profile.scale", "must be > 0", scale));
        }
        if angles_deg.len() != values.len() {
            return Err(ParamError::with_value(
                FV,
                "must have as many entries as angles (value shown: its length)",
                values.len() as f64,
            ));
        }
        if angles_deg.len() < 2 {
            return Err(ParamError::new(FA, "needs at least two vertical angles"));
        }
        for (k, (&a, &v)) in angles_deg.iter().zip(values).enumerate() {
            let a = finite(FA, a)?;
            let v = finite(FV, v)?;
            if !(0.0..=180.0).contains(&a) {
                return Err(ParamError::with_value(FA, "each must lie in [0, 180] degrees", a));
            }
            if k > 0 && !(a > angles_deg[k - 1]) {
                return Err(ParamError::with_value(FA, "must increase strictly", a));
            }
            if v < 0.0 {
                return Err(ParamError::with_value(FV, "each must be >= 0", v));
            }
        }
        if values.iter().all(|&v| v == 0.0) {
            return Err(ParamError::new(FV, "must not all be zero"));
        }
        // knots in increasing cos, dropping the inner knots of zero runs
        let total = angles_deg.len();
        let mut t = Table {
            n: 0,
            c: [0.0; MAX_KNOTS],
            y: [0.0; MAX_KNOTS],
            m: [0.0; MAX_KNOTS],
            open_lo: angles_deg[total - 1] == 180.0,
            open_hi: angles_deg[0] == 0.0,
        };
        let rad = math::PI / 180.0;
        for k in (0..total).rev() {
            let inner_zero = values[k] == 0.0 && k + 1 < total && k > 0 && values[k + 1] == 0.0 && values[k - 1] == 0.0;
            if inner_zero {
                continue;
            }
            if t.n == MAX_KNOTS {
                return Err(ParamError::with_value(
                    FA,
                    "too many knots for the inline table (MAX_KNOTS = 64 after dropping zero runs; value shown: the count given)",
                    total as f64,
                ));
            }
            let a = angles_deg[k];
            t.c[t.n] = if a == 0.0 {
                1.0
            } else if a == 180.0 {
                -1.0
            } else if a == 90.0 {
                0.0
            } else {
                math::cos(a * rad)
            };
            t.y[t.n] = scale * values[k];
            t.n += 1;
        }
        for i in 1..t.n {
            if !(t.c[i] > t.c[i - 1]) {
                return Err(ParamError::with_value(
                    FA,
                    "two angles have the same cosine in f64 (too close together)",
                    t.c[i],
                ));
            }
        }
        t.slopes_fritsch_carlson();
        Ok(t)
    }

    fn slopes_fritsch_carlson(&mut self) {
        let n = self.n;
        let h = |i: usize| self.c[i + 1] - self.c[i];
        let d = |i: usize| (self.y[i + 1] - self.y[i]) / (self.c[i + 1] - self.c[i]);
        let mut m = [0.0; MAX_KNOTS];
        if n == 2 {
            m[0] = d(0);
            m[1] = d(0);
        } else {
            for i in 1..n - 1 {
                let (d0, d1) = (d(i - 1), d(i));
                m[i] = if d0 * d1 <= 0.0 {
                    0.0
                } else {
                    (h(i) * d0 + h(i - 1) * d1) / (h(i - 1) + h(i))
                };
            }
            // one-sided three-point ends (pchip)
            let end = |h0: f64, h1: f64, d0: f64, d1: f64| {
                let e = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
                if e * d0 <= 0.0 {
                    0.0
                } else if d0 * d1 <= 0.0 && math::abs(e) > 3.0 * math::abs(d0) {
                    3.0 * d0
                } else {
                    e
                }
            };
            m[0] = end(h(0), h(1), d(0), d(1));
            m[n - 1] = end(h(n - 2), h(n - 3), d(n - 2), d(n - 3));
        }
        // Fritsch-Carlson: a^2 + b^2 <= 9 on each interval
        for i in 0..n - 1 {
            let di = d(i);
            if di == 0.0 {
                m[i] = 0.0;
                m[i + 1] = 0.0;
                continue;
            }
            let (a, b) = (m[i] / di, m[i + 1] / di);
            let s = a * a + b * b;
            if s > 9.0 {
                let tau = 3.0 / math::sqrt(s);
                m[i] = tau * a * di;
                m[i + 1] = tau * b * di;
            }
        }
        self.m = m;
    }

    /// The interval `i` with `c_i <= c <= c_{i+1}`, or `None` outside the table.
    fn interval(&self, c: f64) -> Option<usize> {
        let n = self.n;
        if c < self.c[0] {
            return if self.open_lo && c.is_finite() { Some(0) } else { None };
        }
        if c > self.c[n - 1] {
            return if self.open_hi && c.is_finite() {
                Some(n - 2)
            } else {
                None
            };
        }
        if c.is_nan() {
            return None;
        }
        // largest i <= n - 2 with c_i <= c
        let (mut lo, mut hi) = (0, n - 1);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if self.c[mid] <= c {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(lo)
    }

    fn dark(&self, i: usize) -> bool {
        self.y[i] == 0.0 && self.y[i + 1] == 0.0 && self.m[i] == 0.0 && self.m[i + 1] == 0.0
    }

    /// The cubic of interval `i` at `c`, for any [`Scalar`].
    #[inline]
    pub fn cubic<S: Scalar>(&self, i: usize, c: S) -> S {
        let h = self.c[i + 1] - self.c[i];
        let d = (self.y[i + 1] - self.y[i]) / h;
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let a = (3.0 * d - 2.0 * m0 - m1) / h;
        let b = (m0 + m1 - 2.0 * d) / (h * h);
        let t = c - self.c[i];
        ((t * b + a) * t + m0) * t + self.y[i]
    }

    /// The cosine at or below which the profile is zero: `c_j` of the first
    /// interval that is not dark (`-1` or less when light reaches 180 degrees).
    pub fn cos_dark_below(&self) -> f64 {
        for i in 0..self.n - 1 {
            if !self.dark(i) {
                return if i == 0 && self.open_lo { -1.0 } else { self.c[i] };
            }
        }
        1.0
    }
}

/// A glTF `KHR_lights_punctual` cone: angles in degrees, with their cosines
/// cached. `omc_* = 1 - cos_*`, computed as `2 sin^2(angle/2)`: a narrow
/// cone's falloff is evaluated from `1 - cos_l` without cancellation. The
/// fields are private so that the cache cannot disagree with the angles;
/// build one with [`Profile::cone`].
///
/// ```
/// use airlight_core::Profile;
/// let Profile::Cone(c) = Profile::cone(20.0, 30.0).unwrap() else { unreachable!() };
/// assert_eq!((c.inner_deg(), c.outer_deg()), (20.0, 30.0));
/// assert!((c.cos_outer() - 30f64.to_radians().cos()).abs() < 1e-16);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    inner_deg: f64,
    outer_deg: f64,
    cos_inner: f64,
    cos_outer: f64,
    omc_inner: f64,
    omc_outer: f64,
}

impl Cone {
    /// Inner angle, degrees, in `[0, 90)`: full intensity inside it.
    pub fn inner_deg(&self) -> f64 {
        self.inner_deg
    }
    /// Outer angle, degrees, in `(inner, 90]`: dark outside it.
    pub fn outer_deg(&self) -> f64 {
        self.outer_deg
    }
    /// `cos(inner angle)`.
    pub fn cos_inner(&self) -> f64 {
        self.cos_inner
    }
    /// `cos(outer angle)`.
    pub fn cos_outer(&self) -> f64 {
        self.cos_outer
    }
    /// `1 - cos(inner angle)`: `2 sin^2(inner/2)` below 60 degrees, `1 - cos` above.
    pub fn omc_inner(&self) -> f64 {
        self.omc_inner
    }
    /// `1 - cos(outer angle)`: `2 sin^2(outer/2)` below 60 degrees, `1 - cos` above.
    pub fn omc_outer(&self) -> f64 {
        self.omc_outer
    }
    /// Whether the falloff `s` is best formed from `cos_l` (a wide cone)
    /// rather than from `1 - cos_l` (docs/numerics.md section 7). Near the
    /// outer edge, `s = (omc_o - omc)/(omc_o - omc_i)` carries the relative
    /// error `eps omc_o / (omc_o - omc)` (the rounding of `omc` near `omc_o`),
    /// `s = (cos_l - cos_o)/(cos_i - cos_o)` the error
    /// `eps (|cos_l| + |cos_o|) / (cos_l - cos_o)`: the cosine form is the
    /// better one where `2 cos_o < omc_o`, i.e. `cos_o < 1/3` (outer angle
    /// above 70.5 degrees). At 90 degrees (`cos_o = 0`) `s = cos_l / cos_i`
    /// keeps the relative accuracy of `cos_l`, where the `1 - cos_l` form lost
    /// `eps / cos_l` (1e-7 at `cos_l = 1e-9`: a light grazing the plane of a
    /// hemispherical spot).
    pub fn by_cos(&self) -> bool {
        2.0 * self.cos_outer < self.omc_outer
    }
}

/// Which analytic branch of the profile a piece of the domain lies in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Regime {
    /// Profile identically zero (outside the cone, or behind a cos_power spot).
    Dark,
    /// Profile identically one (point light, or inside a cone's inner angle).
    Full,
    /// The smooth part: `cos^e` for cos > 0, or the cone's falloff `s^2`.
    Smooth,
    /// A tabulated profile's cubic on the interval between its knots `i` and
    /// `i + 1` (in increasing cosine), [`Table::cubic`].
    Interval(u16),
}

impl Profile {
    /// `max(cos_l, 0)^exponent`; the exponent must be finite and `> 0`.
    ///
    /// ```
    /// use airlight_core::Profile;
    /// assert_eq!(Profile::cos_power(2.0).unwrap().eval(0.5), 0.25);
    /// assert!(Profile::cos_power(0.0).is_err());
    /// ```
    pub fn cos_power(exponent: f64) -> Result<Self, ParamError> {
        let e = finite("light.profile.exponent", exponent)?;
        if e > 0.0 {
            Ok(Profile::CosPower { exponent: e })
        } else {
            Err(ParamError::with_value("light.profile.exponent", "must be > 0", e))
        }
    }

    /// The glTF cone of inner and outer angles in degrees,
    /// `0 <= inner < outer <= 90`.
    ///
    /// ```
    /// use airlight_core::Profile;
    /// let p = Profile::cone(20.0, 30.0).unwrap();
    /// assert_eq!(p.eval(1.0), 1.0);
    /// assert!(Profile::cone(30.0, 20.0).is_err());
    /// ```
    pub fn cone(inner_deg: f64, outer_deg: f64) -> Result<Self, ParamError> {
        let i = finite("light.profile.inner_angle", inner_deg)?;
        let o = finite("light.profile.outer_angle", outer_deg)?;
        if !(0.0..90.0).contains(&i) {
            return Err(ParamError::with_value(
                "light.profile.inner_angle",
                "must lie in [0, 90) degrees",
                i,
            ));
        }
        if !(o > i && o <= 90.0) {
            return Err(ParamError::with_value(
                "light.profile.outer_angle",
                "must be greater than inner_angle and at most 90 degrees",
                o,
            ));
        }
        let rad = math::PI / 180.0;
        // cos(deg) = sin(90 - deg) from 45 degrees up: the complement is exact in degrees, so a
        // 90 degree edge is cos_l = 0 exactly (cos(pi/2 rounded) = 6.1e-17 put
        // the edge of a cone whose axis is perpendicular to the ray at
        // nu ~ 3e-17, a kink 1e-17 from nu = 0; docs/numerics.md section 6), and
        // near 90 the cosine keeps its relative accuracy.
        // (below 45 degrees the cosine of the angle itself, as before)
        let cos = |deg: f64| {
            if deg < 45.0 {
                math::cos(deg * rad)
            } else {
                math::sin((90.0 - deg) * rad)
            }
        };
        // 1 - cos = 2 sin^2(deg/2) (no cancellation) below 60 degrees; above,
        // cos <= 1/2 and 1 - cos is exact to half an ulp (and 1 at 90, in step
        // with cos = 0, where 2 sin^2(45) rounds to 1 - 2^-52)
        let omc = |deg: f64| {
            if deg >= 60.0 {
                1.0 - cos(deg)
            } else {
                let s = math::sin(0.5 * deg * rad);
                2.0 * s * s
            }
        };
        Ok(Profile::Cone(Cone {
            inner_deg: i,
            outer_deg: o,
            cos_inner: cos(i),
            cos_outer: cos(o),
            omc_inner: omc(i),
            omc_outer: omc(o),
        }))
    }

    /// A tabulated profile ([`Table`]): vertical angles in degrees (in
    /// `[0, 180]`, strictly increasing, at least two), the relative
    /// intensities there (finite, `>= 0`, not all zero), and a `scale > 0`
    /// that multiplies them (conventions.md section 3: for an IES file, the
    /// candelas times the file's multiplier; `scale` maps candela to the
    /// scene's intensity unit).
    ///
    /// ```
    /// use airlight_core::Profile;
    /// assert!(Profile::tabulated(&[0.0, 90.0], &[1.0, 0.0], 1.0).is_ok());
    /// assert_eq!(Profile::tabulated(&[0.0, 0.0], &[1.0, 0.0], 1.0).unwrap_err().field, "light.profile.angles");
    /// ```
    pub fn tabulated(angles_deg: &[f64], values: &[f64], scale: f64) -> Result<Self, ParamError> {
        Table::build(angles_deg, values, scale).map(Profile::Tabulated)
    }

    /// Checks the parameters (a `CosPower` can be written literally).
    pub fn validate(&self) -> Result<(), ParamError> {
        match *self {
            Profile::Uniform => Ok(()),
            Profile::CosPower { exponent } => Profile::cos_power(exponent).map(|_| ()),
            Profile::Cone(c) => Profile::cone(c.inner_deg, c.outer_deg).map(|_| ()),
            // private fields: only `Profile::tabulated` builds one
            Profile::Tabulated(_) => Ok(()),
        }
    }

    /// [`Profile::kinks`] of a profile that is not tabulated (at most two
    /// cosines; `out` needs room for two); 0 for a tabulated one.
    pub(crate) fn analytic_kinks(&self, out: &mut [f64]) -> usize {
        match *self {
            Profile::Uniform | Profile::Tabulated(_) => 0,
            Profile::CosPower { .. } => {
                out[0] = 0.0;
                1
            }
            Profile::Cone(c) => {
                out[0] = c.cos_outer;
                out[1] = c.cos_inner;
                2
            }
        }
    }

    /// The cosines at which the profile has a kink (at most [`MAX_KNOTS`]),
    /// written to `out`; returns how many.
    pub fn kinks(&self, out: &mut [f64; MAX_KNOTS]) -> usize {
        match *self {
            Profile::Uniform | Profile::CosPower { .. } | Profile::Cone(_) => self.analytic_kinks(out),
            Profile::Tabulated(ref t) => {
                let mut k = 0;
                for i in 0..t.n {
                    let c = t.c[i];
                    if c <= -1.0 || c >= 1.0 {
                        continue;
                    }
                    // inside a zero run (dark on both sides) the knot is no kink
                    let dark_below = if i == 0 { true } else { t.dark(i - 1) };
                    let dark_above = if i + 1 == t.n { true } else { t.dark(i) };
                    if dark_below && dark_above && t.y[i] == 0.0 {
                        continue;
                    }
                    out[k] = c;
                    k += 1;
                }
                k
            }
        }
    }

    /// The regime at cosine `c` (decided on the value, so a piece between two
    /// consecutive kinks is classified by its midpoint).
    pub fn regime(&self, c: f64) -> Regime {
        match *self {
            Profile::Uniform => Regime::Full,
            Profile::CosPower { .. } => {
                if c > 0.0 {
                    Regime::Smooth
                } else {
                    Regime::Dark
                }
            }
            Profile::Cone(k) => {
                if c <= k.cos_outer {
                    Regime::Dark
                } else if c >= k.cos_inner {
                    Regime::Full
                } else {
                    Regime::Smooth
                }
            }
            Profile::Tabulated(ref t) => match t.interval(c) {
                Some(i) if !t.dark(i) => Regime::Interval(i as u16),
                _ => Regime::Dark,
            },
        }
    }

    /// The profile's value at cosine `c` in f64 (with the clamps).
    pub fn eval(&self, c: f64) -> f64 {
        let r = self.regime(c);
        self.eval_regime(r, c)
    }

    /// The profile's analytic branch `regime` at `c`, for any [`Scalar`]
    /// (`Dark` 0, `Full` 1, `Smooth` [`Self::eval_smooth`], `Interval(i)`
    /// the table's cubic `i`).
    #[inline]
    pub fn eval_regime<S: Scalar>(&self, regime: Regime, c: S) -> S {
        match regime {
            Regime::Dark => S::constant(0.0),
            Regime::Full => S::constant(1.0),
            Regime::Smooth => self.eval_smooth(c),
            Regime::Interval(i) => match *self {
                Profile::Tabulated(ref t) => t.cubic(i as usize, c),
                _ => self.eval_smooth(c),
            },
        }
    }

    /// The analytic branch of the smooth regime, for any [`Scalar`]; valid
    /// where `regime` is `Smooth`.
    #[inline]
    pub fn eval_smooth<S: Scalar>(&self, c: S) -> S {
        match *self {
            Profile::Uniform => S::constant(1.0),
            Profile::CosPower { exponent } => {
                // a small integer exponent by repeated squaring (at most 2 log2(e)
                // roundings: <= 12 eps relative for e <= 64, against the
                // exponent's own amplification e eps of the rounding of cos_l)
                if exponent <= 64.0 && math::is_integer(exponent) {
                    powi_small(c, exponent as u32)
                } else {
                    c.powf(exponent)
                }
            }
            Profile::Cone(k) => {
                let s = (c - k.cos_outer) * (1.0 / (k.cos_inner - k.cos_outer));
                s * s
            }
            Profile::Tabulated(ref t) => match t.interval(c.value()) {
                Some(i) => t.cubic(i, c),
                None => S::constant(0.0),
            },
        }
    }

    /// The cone's regime from `omc = 1 - cos_l` (other profiles: from `1 - omc`).
    pub fn regime_omc(&self, omc: f64) -> Regime {
        match *self {
            Profile::Cone(k) => {
                if omc >= k.omc_outer {
                    Regime::Dark
                } else if omc <= k.omc_inner {
                    Regime::Full
                } else {
                    Regime::Smooth
                }
            }
            p => p.regime(1.0 - omc),
        }
    }

    /// The cone's falloff `s^2` from `omc = 1 - cos_l`:
    /// `s = (omc_outer - omc)/(omc_outer - omc_inner)`, with no difference of
    /// two numbers near 1 (valid where `regime_omc` is `Smooth`).
    #[inline]
    pub fn eval_cone_omc<S: Scalar>(&self, omc: S) -> S {
        match *self {
            Profile::Cone(k) => {
                let s = (-omc + k.omc_outer) * (1.0 / (k.omc_outer - k.omc_inner));
                s * s
            }
            _ => self.eval_smooth(-omc + 1.0),
        }
    }

    /// The profile's name in the query format (`uniform`, `cos_power`, `cone`, `ies`).
    pub fn name(&self) -> &'static str {
        match self {
            Profile::Uniform => "uniform",
            Profile::CosPower { .. } => "cos_power",
            Profile::Cone(_) => "cone",
            Profile::Tabulated(_) => "ies",
        }
    }
}

/// A light of unit intensity: position, axis and profile. The intensity
/// (a colour) multiplies the air-light outside, so that a grey medium is
/// integrated once for all three channels.
///
/// ```
/// use airlight_core::{Light, Profile};
/// let l = Light::spot([0.0; 3], [0.0, 0.0, -2.0], Profile::cone(10.0, 20.0).unwrap()).unwrap();
/// assert_eq!(l.axis(), [0.0, 0.0, -1.0]);
/// assert_eq!(l.profile_towards([0.0, 0.0, -5.0]), 1.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    position: Vec3,
    axis: Vec3,
    profile: Profile,
}

impl Light {
    /// A point light at `position` (finite).
    ///
    /// ```
    /// use airlight_core::Light;
    /// let l = Light::point([1.0, 2.0, 3.0]).unwrap();
    /// assert_eq!(l.profile_towards([0.0; 3]), 1.0);
    /// assert!(Light::point([f64::NAN, 0.0, 0.0]).is_err());
    /// ```
    pub fn point(position: Vec3) -> Result<Self, ParamError> {
        check_vec("light.position", position)?;
        Ok(Light {
            position,
            axis: [0.0, 0.0, 1.0],
            profile: Profile::Uniform,
        })
    }

    /// A spot light; `direction` is normalised here.
    pub fn spot(position: Vec3, direction: Vec3, profile: Profile) -> Result<Self, ParamError> {
        check_vec("light.position", position)?;
        check_vec("light.direction", direction)?;
        profile.validate()?;
        let axis = math::normalize(direction).ok_or(ParamError::new("light.direction", "must be a non-zero vector"))?;
        Ok(Light {
            position,
            axis,
            profile,
        })
    }

    /// The position (length units).
    pub fn position(&self) -> Vec3 {
        self.position
    }
    /// The unit axis (`[0, 0, 1]`, unused, for a point light).
    pub fn axis(&self) -> Vec3 {
        self.axis
    }
    /// The emission profile.
    pub fn profile(&self) -> Profile {
        self.profile
    }

    /// The emission profile, borrowed ([`profile`](Self::profile) copies it:
    /// a tabulated one is about 1.5 kB).
    pub fn profile_ref(&self) -> &Profile {
        &self.profile
    }

    /// The profile towards point `p` (1 for a point light).
    pub fn profile_towards(&self, p: Vec3) -> f64 {
        match self.profile {
            Profile::Uniform => 1.0,
            _ => {
                let d = math::sub(p, self.position);
                let r = math::norm(d);
                if r == 0.0 {
                    return 0.0;
                }
                self.profile.eval(math::dot(d, self.axis) / r)
            }
        }
    }
}

pub(crate) fn check_vec(field: &'static str, v: Vec3) -> Result<Vec3, ParamError> {
    for x in v {
        finite(field, x)?;
    }
    Ok(v)
}

/// `c^n` for `n >= 1` by repeated squaring (values and series alike).
#[inline]
fn powi_small<S: Scalar>(c: S, mut n: u32) -> S {
    let mut base = c;
    let mut acc: Option<S> = None;
    loop {
        if n & 1 == 1 {
            acc = Some(match acc {
                Some(a) => a * base,
                None => base,
            });
        }
        n >>= 1;
        if n == 0 {
            return acc.unwrap_or(S::constant(1.0));
        }
        base = base * base;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::series::Series;

    #[test]
    fn cone_is_gltf_attenuation() {
        let p = Profile::cone(20.0, 30.0).unwrap();
        assert_eq!(p.eval(1.0), 1.0);
        assert_eq!(p.eval(math::cos(31f64.to_radians())), 0.0);
        let c = 0.5 * (math::cos(20f64.to_radians()) + math::cos(30f64.to_radians()));
        assert!((p.eval(c) - 0.25).abs() < 1e-15);
    }

    #[test]
    fn hemisphere_edge_is_exactly_zero() {
        // a 90 degree cone's edge is cos_l = 0 exactly (not cos(pi/2 rounded) = 6.1e-17)
        let Profile::Cone(k) = Profile::cone(0.0, 90.0).unwrap() else {
            unreachable!()
        };
        assert_eq!((k.cos_outer(), k.omc_outer()), (0.0, 1.0));
        assert!(k.by_cos());
        // near 90 degrees the cosine keeps its relative accuracy (cos(o rad) is off by 6e-17 absolute)
        let Profile::Cone(k) = Profile::cone(10.0, 89.999999).unwrap() else {
            unreachable!()
        };
        let want = 1.7453292475877967e-8; // mpmath: cos(89.999999 as f64, degrees)
        assert!((k.cos_outer() - want).abs() < 4.0 * f64::EPSILON * want);
        // narrow cones keep the 1 - cos form
        let Profile::Cone(k) = Profile::cone(0.0, 60.0).unwrap() else {
            unreachable!()
        };
        assert!(!k.by_cos());
    }

    #[test]
    fn cos_power_clamps_behind() {
        let p = Profile::cos_power(3.0).unwrap();
        assert_eq!(p.eval(-0.5), 0.0);
        assert!((p.eval(0.5) - 0.125).abs() < 1e-16);
    }

    #[test]
    fn validation_names_the_field() {
        assert_eq!(
            Profile::cone(30.0, 20.0).unwrap_err().field,
            "light.profile.outer_angle"
        );
        assert_eq!(
            Profile::cone(-1.0, 20.0).unwrap_err().field,
            "light.profile.inner_angle"
        );
        assert_eq!(
            Profile::cone(10.0, 91.0).unwrap_err().field,
            "light.profile.outer_angle"
        );
        assert_eq!(Profile::cos_power(0.0).unwrap_err().field, "light.profile.exponent");
        assert_eq!(
            Light::spot([0.0; 3], [0.0; 3], Profile::Uniform).unwrap_err().field,
            "light.direction"
        );
        assert_eq!(Light::point([f64::NAN, 0.0, 0.0]).unwrap_err().field, "light.position");
    }

    #[test]
    fn smooth_branch_series_matches_values() {
        let p = Profile::cos_power(7.5).unwrap();
        let s = p.eval_smooth(Series::<10>::variable(0.6, 0.1));
        assert!((s.eval(0.3) - p.eval(0.63)).abs() < 1e-13);
    }
}
