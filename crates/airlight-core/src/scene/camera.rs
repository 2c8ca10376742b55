//! The pinhole camera of conventions.md section 6.
//!
//! Right-handed: `forward = normalize(look_at - position)`,
//! `right = normalize(forward x up)`, `up' = right x forward`. Pixel `(i, j)`
//! (column `i` from the left, row `j` from the top) at sub-pixel offset
//! `(sx, sy)` in `[0, 1)^2` (`(0.5, 0.5)` is the centre) looks along
//!
//! ```text
//! x = (2 (i + sx)/width - 1) tan(fov_y/2) width/height
//! y = (1 - 2 (j + sy)/height) tan(fov_y/2)
//! dir = normalize(forward + x right + y up')
//! ```
//!
//! With `n` samples per pixel the offsets are stratified: an `m x m` grid of
//! cell centres when `n = m^2`, otherwise the rank-1 lattice
//! `((s + 1/2)/n, ((s p mod n) + 1/2)/n)` with `p` the integer nearest
//! `0.618 n` that is coprime to `n` (a Fibonacci-like lattice), which has one
//! point in each of the `n` columns and each of the `n` rows. Both are
//! deterministic.

use crate::error::{finite, ParamError};
use crate::math::{self, Vec3};

/// The largest width or height accepted.
pub const MAX_RESOLUTION: u32 = 16384;

/// A validated pinhole camera: built by [`Camera::new`], which derives the
/// orthonormal frame and `tan(fov_y/2)`; the fields are read through
/// accessors so that the cached values cannot disagree with the others.
///
/// ```
/// use airlight_core::scene::Camera;
/// let c = Camera::new([0.0; 3], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0], 90.0, 4, 2).unwrap();
/// assert_eq!((c.width(), c.height()), (4, 2));
/// let d = c.direction(2, 1, 0.0, 0.0); // the image centre
/// assert!((d[2] + 1.0).abs() < 1e-15);
/// assert!(Camera::new([0.0; 3], [0.0; 3], [0.0, 1.0, 0.0], 90.0, 4, 2).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    position: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    fov_y: f64,
    width: u32,
    height: u32,
    tan_half: f64,
}

impl Camera {
    /// Checks every parameter; the fields named in errors are the scene file's.
    pub fn new(
        position: Vec3,
        look_at: Vec3,
        up: Vec3,
        fov_y: f64,
        width: u32,
        height: u32,
    ) -> Result<Self, ParamError> {
        for (f, v) in [
            ("camera.position", position),
            ("camera.look_at", look_at),
            ("camera.up", up),
        ] {
            for x in v {
                finite(f, x)?;
            }
        }
        let forward = math::normalize(math::sub(look_at, position))
            .ok_or(ParamError::new("camera.look_at", "must differ from camera.position"))?;
        math::normalize(up).ok_or(ParamError::new("camera.up", "must be a non-zero vector"))?;
        let right = math::normalize(math::cross(forward, up)).ok_or(ParamError::new(
            "camera.up",
            "must not be parallel to the viewing direction",
        ))?;
        let up = math::cross(right, forward);
        let fov_y = finite("camera.fov_y", fov_y)?;
        if !(fov_y > 0.0 && fov_y < 180.0) {
            return Err(ParamError::with_value(
                "camera.fov_y",
                "must lie in (0, 180) degrees",
                fov_y,
            ));
        }
        check_resolution("camera.width", width)?;
        check_resolution("camera.height", height)?;
        let tan_half = math::tan(0.5 * fov_y * math::PI / 180.0);
        Ok(Camera {
            position,
            forward,
            right,
            up,
            fov_y,
            width,
            height,
            tan_half,
        })
    }

    /// The eye point.
    pub fn position(&self) -> Vec3 {
        self.position
    }
    /// Unit viewing direction.
    pub fn forward(&self) -> Vec3 {
        self.forward
    }
    /// Unit vector to the image's right, `forward x up`.
    pub fn right(&self) -> Vec3 {
        self.right
    }
    /// Unit vector to the image's top, `right x forward`.
    pub fn up(&self) -> Vec3 {
        self.up
    }
    /// Vertical field of view in degrees, in (0, 180).
    pub fn fov_y(&self) -> f64 {
        self.fov_y
    }
    /// Image width, pixels, in `1..=MAX_RESOLUTION`.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Image height, pixels, in `1..=MAX_RESOLUTION`.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// `tan(fov_y / 2)`.
    pub fn tan_half(&self) -> f64 {
        self.tan_half
    }

    /// The same camera at another resolution.
    pub fn with_resolution(self, width: u32, height: u32) -> Result<Self, ParamError> {
        check_resolution("camera.width", width)?;
        check_resolution("camera.height", height)?;
        Ok(Camera { width, height, ..self })
    }

    /// The unit direction through pixel `(i, j)` at offset `(sx, sy)` in the pixel.
    pub fn direction(&self, i: u32, j: u32, sx: f64, sy: f64) -> Vec3 {
        let (w, h) = (self.width as f64, self.height as f64);
        let x = (2.0 * (i as f64 + sx) / w - 1.0) * self.tan_half * w / h;
        let y = (1.0 - 2.0 * (j as f64 + sy) / h) * self.tan_half;
        let d = math::add(
            self.forward,
            math::add(math::scale(self.right, x), math::scale(self.up, y)),
        );
        // |d| >= 1: never zero.
        math::scale(d, 1.0 / math::norm(d))
    }
}

fn check_resolution(field: &'static str, v: u32) -> Result<(), ParamError> {
    if v == 0 || v > MAX_RESOLUTION {
        Err(ParamError::with_value(field, "must lie in 1..=16384", v as f64))
    } else {
        Ok(())
    }
}

/// Sub-pixel offset of sample `s` of `n` (see the module docs).
pub fn sample_offset(s: u32, n: u32) -> (f64, f64) {
    let m = isqrt(n);
    if m * m == n {
        let (a, b) = (s % m, s / m);
        ((a as f64 + 0.5) / m as f64, (b as f64 + 0.5) / m as f64)
    } else {
        let mut p = ((n as f64 * 0.618_033_988_749_894_9) as u32).max(1);
        while gcd(p, n) != 1 {
            p += 1;
        }
        let y = ((s as u64 * p as u64) % n as u64) as f64;
        ((s as f64 + 0.5) / n as f64, (y + 0.5) / n as f64)
    }
}

fn gcd(mut a: u32, mut b: u32) -> u32 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

fn isqrt(n: u32) -> u32 {
    let mut m = math::sqrt(n as f64) as u32;
    while m * m > n {
        m -= 1;
    }
    while (m + 1) * (m + 1) <= n {
        m += 1;
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam(w: u32, h: u32) -> Camera {
        Camera::new([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0], 90.0, w, h).unwrap()
    }

    #[test]
    fn basis_is_right_handed() {
        let c = cam(4, 2);
        // forward +z, up +y: right = z x y = -x.
        assert_eq!(c.right, [-1.0, 0.0, 0.0]);
        assert_eq!(c.up, [0.0, 1.0, 0.0]);
    }

    #[test]
    fn pixel_centres_follow_the_formula() {
        let c = cam(4, 2);
        // i = 3: x = (2 * 3.5/4 - 1) * 1 * 2 = 1.5; j = 0: y = (1 - 0.5) = 0.5
        let d = c.direction(3, 0, 0.5, 0.5);
        let n = (1.0f64 + 1.5 * 1.5 + 0.25).sqrt();
        let want = [-1.5 / n, 0.5 / n, 1.0 / n];
        for k in 0..3 {
            assert!((d[k] - want[k]).abs() < 1e-15);
        }
    }

    #[test]
    fn bad_parameters_name_the_field() {
        let e = |r: Result<Camera, ParamError>| r.unwrap_err().field;
        let o = [0.0; 3];
        let z = [0.0, 0.0, 1.0];
        let y = [0.0, 1.0, 0.0];
        assert_eq!(e(Camera::new(o, o, y, 50.0, 4, 4)), "camera.look_at");
        assert_eq!(e(Camera::new(o, z, o, 50.0, 4, 4)), "camera.up");
        assert_eq!(e(Camera::new(o, z, z, 50.0, 4, 4)), "camera.up");
        assert_eq!(e(Camera::new(o, z, y, 180.0, 4, 4)), "camera.fov_y");
        assert_eq!(e(Camera::new(o, z, y, 0.0, 4, 4)), "camera.fov_y");
        assert_eq!(e(Camera::new(o, z, y, f64::NAN, 4, 4)), "camera.fov_y");
        assert_eq!(e(Camera::new(o, z, y, 50.0, 0, 4)), "camera.width");
        assert_eq!(e(Camera::new(o, z, y, 50.0, 4, 16385)), "camera.height");
        assert!(Camera::new(o, z, y, 50.0, 16384, 1).is_ok());
    }

    #[test]
    fn samples_are_stratified() {
        assert_eq!(sample_offset(0, 1), (0.5, 0.5));
        for n in [2u32, 3, 4, 5, 8, 9, 16] {
            let mut cols = alloc::vec![false; n as usize];
            let mut rows = alloc::vec![false; n as usize];
            for s in 0..n {
                let (x, y) = sample_offset(s, n);
                assert!((0.0..1.0).contains(&x) && (0.0..1.0).contains(&y));
                cols[(x * n as f64) as usize] = true;
                rows[(y * n as f64) as usize] = true;
            }
            let m = isqrt(n);
            if m * m != n {
                assert!(cols.iter().all(|&c| c) && rows.iter().all(|&r| r), "n = {n}");
            }
        }
    }
}
