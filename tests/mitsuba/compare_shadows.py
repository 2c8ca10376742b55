#!/usr/bin/env python3
"""Volumetric shadows against an independent renderer: Mitsuba 3 (issue 11).

    python3 tests/mitsuba/compare_shadows.py [SCENE.toml ...] [--airlight target/release/airlight]
                                             [--mitsuba-spp 4096] [--seeds 1 2] [--out DIR]

For each scene (default: tests/mitsuba/shadows.toml and shadows_hg.toml) this renders

  * ours, CPU, volumetric shadows on (the scene's [render] table: `auto`, its tolerance and
    samples_per_pixel, stratified inside the pixel),
  * ours with `--no-volumetric-shadows` (surfaces keep their shadow rays),
  * Mitsuba 3 (`scalar_rgb`, integrator `volpath` with `max_depth = 2`: single scattering in the
    medium plus direct light on surfaces, both with shadow rays through the scene) twice, with two
    seeds, so that the difference of the two shows Mitsuba's own noise,

and prints, for each pair, three measures (without the 8x8 pixels around each light's image,
where neither renderer's pixel mean is converged: see `light_mask`): the relative L1 error
`sum |a - b| / sum |b|` over all pixels and channels; the same over the means of 8x8 pixel blocks (Mitsuba's noise drops about 8x,
the shadows, tens of pixels across, stay); and the relative difference of the image means.
The two Mitsuba images are independent, so `M1 vs M2` has about sqrt(2) times the noise of one
Mitsuba image against the truth: an exact renderer should land near `(M1 vs M2) / sqrt(2)` against
each, and the unshadowed image far outside it. `--reuse` recomputes the table from the images
already in `--out`.

The scene is translated to Mitsuba with the conventions of docs/conventions.md:
  * medium: `homogeneous`, sigma_t, albedo = sigma_s / sigma_t, filling all space (the sensor is
    in it; the shapes carry no media, so every ray stays in it); phase `isotropic` or `hg` with
    the same g (positive g scatters forward in both);
  * point light: Mitsuba's `point` intensity is radiant intensity (W/sr), as ours;
  * surfaces: `twosided` `diffuse` with reflectance = albedo (ours are two-sided Lambertian);
    the plane becomes a `rectangle` of half-size 400 (the fog, e^{-sigma_t 400}, hides its edge),
    the box a scaled `cube`, the sphere a `sphere`;
  * camera: `perspective`, `fov_axis = "y"`, `fov = fov_y`, `look_at` from position, look_at, up
    (right = forward x up in both; each run warns if the brighter half of the asymmetric image
    differs between ours and Mitsuba's, as a mirrored camera would make it);
  * pixels: Mitsuba's `box` reconstruction filter averages uniform samples over the pixel square;
    ours averages samples_per_pixel stratified samples over the same square.

Only point lights: Mitsuba's spot falloff differs from the contract's profiles.
Mitsuba is not a dependency of CI: this is a script-based check (`pip install mitsuba`); its
figures are recorded in docs/validation.md.

Mitsuba's sample count is set in the sensor's sampler and the seed passed to `mi.render`
(passing `spp=` to `mi.render` after a first render is reported to corrupt later renders).
"""

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time
import tomllib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
PLANE_HALF_SIZE = 400.0
BLOCK = 8
LIGHT_WINDOW = 4


def rgb(v):
    """A number or [r, g, b] of the scene file as a list of three floats."""
    if isinstance(v, (int, float)):
        return [float(v)] * 3
    if len(v) != 3:
        raise ValueError(f"expected a number or [r, g, b], got {v!r}")
    return [float(x) for x in v]


def phase_dict(phase):
    kind = phase.get("type", "isotropic")
    if kind == "isotropic":
        return {"type": "isotropic"}
    if kind == "hg":
        return {"type": "hg", "g": float(phase["g"])}
    raise ValueError(f"medium.phase: only isotropic and hg translate to Mitsuba exactly, got {kind!r}")


def mitsuba_scene(mi, scene, spp):
    """The scene file (parsed TOML) as a Mitsuba scene dictionary."""
    T = mi.ScalarTransform4f
    cam = scene["camera"]
    med = scene["medium"]
    sigma_s, sigma_t = rgb(med["sigma_s"]), rgb(med["sigma_t"])
    albedo = [s / t if t > 0 else 0.0 for s, t in zip(sigma_s, sigma_t)]
    d = {
        "type": "scene",
        "integrator": {"type": "volpath", "max_depth": 2, "rr_depth": 1000},
        "fog": {
            "type": "homogeneous",
            "sigma_t": {"type": "rgb", "value": sigma_t},
            "albedo": {"type": "rgb", "value": albedo},
            "phase": phase_dict(med.get("phase", {"type": "isotropic"})),
        },
        "sensor": {
            "type": "perspective",
            "fov_axis": "y",
            "fov": float(cam["fov_y"]),
            "near_clip": 1e-4,
            "to_world": T().look_at(origin=cam["position"], target=cam["look_at"], up=cam.get("up", [0, 1, 0])),
            "medium": {"type": "ref", "id": "fog"},
            "film": {
                "type": "hdrfilm",
                "width": int(cam["width"]),
                "height": int(cam["height"]),
                "rfilter": {"type": "box"},
                "pixel_format": "rgb",
            },
            "sampler": {"type": "independent", "sample_count": spp},
        },
    }
    for k, light in enumerate(scene["lights"]):
        if light["type"] != "point":
            raise ValueError(f"lights[{k}]: only point lights (Mitsuba's spot falloff differs)")
        d[f"light{k}"] = {
            "type": "point",
            "position": [float(x) for x in light["position"]],
            "intensity": {"type": "rgb", "value": rgb(light["intensity"])},
        }
    for k, obj in enumerate(scene["objects"]):
        for key in ("translate", "rotate_y", "scale"):
            if key in obj:
                raise ValueError(f"objects[{k}].{key}: not translated (write the box by min/max)")
        bsdf = {"type": "twosided", "material": {"type": "diffuse", "reflectance": {"type": "rgb", "value": rgb(obj["albedo"])}}}
        kind = obj["type"]
        if kind == "plane":
            p = np.array(obj["point"], float)
            n = np.array(obj["normal"], float)
            n /= np.linalg.norm(n)
            helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
            shape = {
                "type": "rectangle",
                "to_world": T().look_at(origin=p.tolist(), target=(p + n).tolist(), up=helper.tolist())
                @ T().scale([PLANE_HALF_SIZE, PLANE_HALF_SIZE, 1.0]),
            }
        elif kind == "sphere":
            shape = {"type": "sphere", "center": [float(x) for x in obj["center"]], "radius": float(obj["radius"])}
        elif kind == "box":
            lo, hi = np.array(obj["min"], float), np.array(obj["max"], float)
            shape = {
                "type": "cube",
                "to_world": T().translate(((lo + hi) / 2).tolist()) @ T().scale(((hi - lo) / 2).tolist()),
            }
        else:
            raise ValueError(f"objects[{k}]: type {kind!r} not translated")
        shape["bsdf"] = bsdf
        d[f"object{k}"] = shape
    return d


def light_mask(scene, shape, half=LIGHT_WINDOW):
    """1, except 0 on the (2 half)^2 pixels around each light's image: there the pixel mean of
    the glow, which grows like 1/h at distance h from the light's line of sight, is not converged
    in either renderer (Mitsuba's next-event estimate of e^{-sigma_t r} / r^2 has unbounded
    variance near a point light; ours is a mean of samples_per_pixel point values of a 1/h peak)."""
    cam = scene["camera"]
    pos = np.array(cam["position"], float)
    f = np.array(cam["look_at"], float) - pos
    f /= np.linalg.norm(f)
    r = np.cross(f, np.array(cam.get("up", [0, 1, 0]), float))
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    h, w = shape[:2]
    tan = math.tan(math.radians(cam["fov_y"]) / 2)
    mask = np.ones(shape)
    for light in scene["lights"]:
        v = np.array(light["position"], float) - pos
        if v @ f <= 0:
            continue
        x, y = (v @ r) / (v @ f), (v @ u) / (v @ f)
        i = (x / (tan * w / h) + 1) / 2 * w
        j = (1 - y / tan) / 2 * h
        i0, j0 = int(round(i)) - half, int(round(j)) - half
        mask[max(j0, 0) : max(j0 + 2 * half, 0), max(i0, 0) : max(i0 + 2 * half, 0)] = 0
    return mask


def read_exr(mi, path):
    return np.array(mi.Bitmap(path), dtype=np.float64)[:, :, :3]


def rel_l1(a, b):
    return float(np.abs(a - b).sum() / np.abs(b).sum())


def blocks(a, k=BLOCK):
    """Means over k x k pixel blocks (the image cropped to whole blocks): Mitsuba's noise drops by
    about k, while the shadows' structure (tens of pixels across) stays."""
    h, w = (a.shape[0] // k) * k, (a.shape[1] // k) * k
    return a[:h, :w].reshape(h // k, k, w // k, k, 3).mean(axis=(1, 3))


def mean_diff(a, b):
    """Relative difference of the image means (all pixels and channels)."""
    return float(a.mean() / b.mean() - 1.0)


def render_ours(mi, airlight, scene_path, out, extra, reuse):
    if reuse and os.path.exists(out):
        return read_exr(mi, out), float("nan")
    cmd = [airlight, "render", scene_path, "-o", out, *extra]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    return read_exr(mi, out), time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="*", default=[os.path.join(HERE, "shadows.toml"), os.path.join(HERE, "shadows_hg.toml")])
    ap.add_argument("--airlight", default=os.path.join(ROOT, "target", "release", "airlight"))
    ap.add_argument("--mitsuba-spp", type=int, default=4096)
    ap.add_argument("--seeds", type=int, nargs=2, default=[1, 2])
    ap.add_argument("--out", default=None, help="directory for the EXR images (default: a temporary one)")
    ap.add_argument("--reuse", action="store_true", help="read the images already in --out instead of rendering")
    args = ap.parse_args()

    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    out = args.out or tempfile.mkdtemp(prefix="airlight-mitsuba-")
    os.makedirs(out, exist_ok=True)
    print(f"Mitsuba {mi.__version__}, scalar_rgb, volpath max_depth = 2, {args.mitsuba_spp} spp, seeds {args.seeds}")
    print()
    print("| scene | measure | ours vs M1 | ours vs M2 | M1 vs M2 | ours without vol. shadows vs M1 | vs M2 |")
    print("|---|---|---|---|---|---|---|")
    times = []
    for scene_path in args.scenes:
        with open(scene_path, "rb") as f:
            scene = tomllib.load(f)
        name = os.path.splitext(os.path.basename(scene_path))[0]
        ours, t_on = render_ours(mi, args.airlight, scene_path, os.path.join(out, f"{name}_ours.exr"), [], args.reuse)
        flat, t_off = render_ours(
            mi, args.airlight, scene_path, os.path.join(out, f"{name}_ours_noshadows.exr"), ["--no-volumetric-shadows"], args.reuse
        )
        ms = mi.load_dict(mitsuba_scene(mi, scene, args.mitsuba_spp))
        imgs, t_m = [], []
        for seed in args.seeds:
            path = os.path.join(out, f"{name}_mitsuba_seed{seed}.exr")
            if args.reuse and os.path.exists(path):
                imgs.append(read_exr(mi, path))
                t_m.append(float("nan"))
                continue
            t0 = time.perf_counter()
            img = np.array(mi.render(ms, seed=seed), dtype=np.float64)[:, :, :3]
            t_m.append(time.perf_counter() - t0)
            mi.Bitmap(img.astype(np.float32)).write(path)
            imgs.append(img)
        m1, m2 = imgs
        if ours.shape != m1.shape:
            sys.exit(f"{scene_path}: image sizes differ: ours {ours.shape}, Mitsuba {m1.shape}")
        mask = light_mask(scene, ours.shape)
        ours, flat, m1, m2 = (x * mask for x in (ours, flat, m1, m2))
        measures = [
            ("rel. L1, pixels", rel_l1, lambda x: x),
            (f"rel. L1, {BLOCK}x{BLOCK} blocks", rel_l1, blocks),
            ("mean / mean - 1", mean_diff, lambda x: x),
        ]
        for label, f, view in measures:
            o, n, a, b = (view(x) for x in (ours, flat, m1, m2))
            row = [f(o, a), f(o, b), f(a, b), f(n, a), f(n, b)]
            print(f"| `{name}` {ours.shape[1]}x{ours.shape[0]} | {label} | " + " | ".join(f"{x:+.4f}" if f is mean_diff else f"{x:.4f}" for x in row) + " |")
        times.append((name, t_on, t_off, t_m))
        # Which half of the image is brighter, as a check of the camera's handedness.
        w = ours.shape[1] // 2
        left_right = [float(np.sign(x[:, :w].sum() - x[:, w:].sum())) for x in (ours, m1)]
        if left_right[0] != left_right[1]:
            print(f"warning: {name}: left/right brightness differs (mirrored camera?)", file=sys.stderr)
        sys.stdout.flush()
    print()
    for name, t_on, t_off, t_m in times:
        ms = ", ".join(f"{t:.0f} s" for t in t_m)
        print(f"{name}: ours {t_on:.1f} s, without volumetric shadows {t_off:.1f} s (CLI, 2 threads); Mitsuba {ms}")
    print(f"images in {out}")
    print(f"(sqrt 2 = {math.sqrt(2):.4f}: an exact renderer is expected near (M1 vs M2) / sqrt 2 against each)")


if __name__ == "__main__":
    main()
