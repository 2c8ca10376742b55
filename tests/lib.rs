//! Shared helpers of the cross-crate tests (the tests are the `[[test]]`
//! targets beside this file; CLI end-to-end tests live in
//! `crates/airlight-cli/tests/`, where the binary is built for them).

use airlight_core::scene::{box_triangles, Camera, Object, RenderSettings, Scene, Shape, Transform};
use airlight_core::{Light, MediumRgb, Method, Phase, Profile};

/// A small stage: non-grey hg haze, a cone spot, a cos_power spot and a
/// point light, a floor, a wall, a rotated box and a sphere.
pub fn stage(width: u32, height: u32, method: Method) -> Scene {
    let camera = Camera::new([0.0, 2.5, -9.0], [0.0, 2.0, 2.0], [0.0, 1.0, 0.0], 45.0, width, height).unwrap();
    let medium = MediumRgb::new([0.05, 0.052, 0.056], [0.06, 0.062, 0.066], Phase::hg(0.55).unwrap()).unwrap();
    let lights = vec![
        (
            Light::spot([-3.0, 6.0, 1.5], [0.45, -1.0, 0.05], Profile::cone(6.0, 11.0).unwrap()).unwrap(),
            [900.0, 60.0, 40.0],
        ),
        (
            Light::spot([0.0, 5.0, -6.0], [0.0, -0.45, 1.0], Profile::cos_power(8.0).unwrap()).unwrap(),
            [160.0, 120.0, 80.0],
        ),
        (Light::point([2.5, 3.0, 1.0]).unwrap(), [20.0, 25.0, 30.0]),
    ];
    let objects = vec![
        Object {
            shape: Shape::Plane {
                point: [0.0; 3],
                normal: [0.0, 1.0, 0.0],
            },
            albedo: [0.25; 3],
        },
        Object {
            shape: Shape::Plane {
                point: [0.0, 0.0, 7.0],
                normal: [0.0, 0.0, -1.0],
            },
            albedo: [0.3, 0.28, 0.32],
        },
        Object {
            shape: Shape::Triangles(
                box_triangles(
                    [-1.0, 0.0, -0.6],
                    [1.0, 0.5, 0.6],
                    &Transform::new([0.0, 0.9, 3.5], 20.0, [1.0; 3]).unwrap(),
                )
                .to_vec(),
            ),
            albedo: [0.5, 0.12, 0.1],
        },
        Object {
            shape: Shape::Sphere {
                center: [0.0, 2.1, 3.5],
                radius: 0.45,
            },
            albedo: [0.8; 3],
        },
    ];
    let settings = RenderSettings {
        method,
        samples_per_pixel: 1,
        background: [0.0; 3],
        volumetric_shadows: true,
    };
    Scene::new(camera, medium, lights, objects, settings).unwrap()
}
