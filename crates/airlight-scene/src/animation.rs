//! The optional `[animation]` table (docs/render.md), beyond
//! conventions.md section 6: it animates a scene for `--frame K`.
//!
//! ```toml
//! [animation]
//! frames = 64            # one turn in 64 frames
//! lights = [0, 1]        # indices into [[lights]] that spin
//! pivot  = [0.0, 0.0, 0.0]   # the vertical (+y) axis they spin about
//! ```
//!
//! Frame `K` turns those lights (position and direction) by `360 K / frames`
//! degrees about the vertical axis through `pivot`, counter-clockwise seen
//! from above (+z towards +x), as `rotate_y` does for objects; frames wrap
//! (`K mod frames`).

use airlight_core::scene::Transform;
use airlight_core::{Light, ParamError};
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AnimationSpec {
    frames: u32,
    #[serde(default)]
    lights: Vec<usize>,
    #[serde(default)]
    pivot: Option<[f64; 3]>,
}

/// The `[animation]` table, validated.
#[derive(Clone, Debug, Deserialize)]
#[serde(try_from = "AnimationSpec")]
pub struct AnimationField {
    /// Frames in one full turn (>= 1).
    pub frames: u32,
    /// Indices into the scene's lights that spin.
    pub lights: Vec<usize>,
    /// A point on the vertical axis they spin about.
    pub pivot: [f64; 3],
}

impl TryFrom<AnimationSpec> for AnimationField {
    type Error = String;
    fn try_from(a: AnimationSpec) -> Result<Self, String> {
        if a.frames == 0 {
            return Err("animation.frames: must be >= 1".into());
        }
        let pivot = a.pivot.unwrap_or([0.0; 3]);
        if pivot.iter().any(|x| !x.is_finite()) {
            return Err("animation.pivot: must be finite".into());
        }
        Ok(AnimationField {
            frames: a.frames,
            lights: a.lights,
            pivot,
        })
    }
}

impl AnimationField {
    /// The degrees frame `k` turns the animated lights by.
    pub fn turn_deg(&self, k: u32) -> f64 {
        let n = self.frames.max(1);
        (k % n) as f64 / n as f64 * 360.0
    }

    /// Turns the animated lights of `lights` to frame `k`. The indices were
    /// checked against the scene's lights when the file was parsed; an index
    /// out of range here is skipped. An error only where a turned position
    /// overflows.
    pub fn apply(&self, lights: &mut [(Light, [f64; 3])], k: u32) -> Result<(), ParamError> {
        let turn = self.turn_deg(k);
        for &i in &self.lights {
            if let Some(l) = lights.get_mut(i) {
                l.0 = spin(&l.0, self.pivot, turn)?;
            }
        }
        Ok(())
    }
}

/// A light turned by `deg` degrees about the vertical axis through `pivot`
/// (an error only where the turned position overflows).
fn spin(l: &Light, pivot: [f64; 3], deg: f64) -> Result<Light, ParamError> {
    let xf = Transform {
        translate: [0.0; 3],
        rotate_y_deg: deg,
        scale: [1.0; 3],
    };
    let rel = [
        l.position()[0] - pivot[0],
        l.position()[1] - pivot[1],
        l.position()[2] - pivot[2],
    ];
    let p = xf.apply(rel);
    let position = [p[0] + pivot[0], p[1] + pivot[1], p[2] + pivot[2]];
    let axis = xf.apply(l.axis());
    match l.profile() {
        airlight_core::Profile::Uniform => Light::point(position),
        profile => Light::spot(position, axis, profile),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quarter_turn_moves_a_light_about_the_pivot() {
        let a = AnimationField {
            frames: 4,
            lights: vec![0],
            pivot: [0.0, 0.0, 1.0],
        };
        assert_eq!(a.turn_deg(1), 90.0);
        assert_eq!(a.turn_deg(5), 90.0);
        let mut lights = vec![(Light::point([0.0, 4.0, 0.0]).unwrap(), [1.0; 3])];
        a.apply(&mut lights, 1).unwrap();
        let p = lights[0].0.position();
        // (0, 4, 0) relative (0, 4, -1) turned 90 degrees: (-1, 4, 0) + pivot.
        assert!(
            (p[0] + 1.0).abs() < 1e-12 && (p[1] - 4.0).abs() < 1e-12 && (p[2] - 1.0).abs() < 1e-12,
            "{p:?}"
        );
    }
}
