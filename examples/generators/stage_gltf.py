#!/usr/bin/env python3
"""Exports the concert stage (examples/stage.toml) to glTF 2.0, and writes a
TOML copy of exactly what the glTF holds, for the check that both render the
same image (crates/airlight-scene/tests/gltf_stage.rs). Run from the
repository root:
    python3 examples/generators/stage_gltf.py
Writes, under examples/gltf/:
    stage.gltf + stage.bin  glTF with an external buffer
    stage.glb               the same as binary glTF
    stage.toml              the sidecar: gltf = "stage.glb", the stage's [medium] and [render]
    stage_meshes.toml       the TOML copy: the same camera, lights and triangle meshes
    stage_meshes/*.obj      its meshes
Standard library only.

What glTF cannot hold exactly is changed in both files alike: the floor and
back wall (infinite planes) become large quads, the mirror ball a UV sphere
(32 x 16), the front-of-house wash (cos^8, not a glTF profile) a cone spot of
0 to 40 degrees; every number is rounded to float32 as glTF stores it.
The TOML copy's camera and light directions are computed from the glTF's
float32 node transforms by the same f64 operations, in the same order, as
airlight-scene's glTF loader (trs, mul, apply in src/gltf/mod.rs), and its
intensities and angles likewise, so the two scenes are the same numbers.
"""
import json
import math
import os
import struct

OUT = "examples/gltf"


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def r(x):  # a TOML / OBJ number that reads back as exactly x
    return repr(float(x))


def vec(v):
    return "[" + ", ".join(r(x) for x in v) + "]"


# ---------------------------------------------------------------- the loader's arithmetic (gltf/mod.rs)

IDENTITY = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]


def trs(t, q, s):
    x, y, z, w = q
    sx, sy, sz = s
    rr = [
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + z * w), 2.0 * (x * z - y * w)],
        [2.0 * (x * y - z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z + x * w)],
        [2.0 * (x * z + y * w), 2.0 * (y * z - x * w), 1.0 - 2.0 * (x * x + y * y)],
    ]
    return [
        [rr[0][0] * sx, rr[0][1] * sx, rr[0][2] * sx, 0.0],
        [rr[1][0] * sy, rr[1][1] * sy, rr[1][2] * sy, 0.0],
        [rr[2][0] * sz, rr[2][1] * sz, rr[2][2] * sz, 0.0],
        [t[0], t[1], t[2], 1.0],
    ]


def mul(a, b):
    return [[a[0][rw] * b[c][0] + a[1][rw] * b[c][1] + a[2][rw] * b[c][2] + a[3][rw] * b[c][3] for rw in range(4)]
            for c in range(4)]


def apply(m, p, w):
    return [m[0][rw] * p[0] + m[1][rw] * p[1] + m[2][rw] * p[2] + m[3][rw] * w for rw in range(3)]


def degrees(rad):
    return rad * (180.0 / math.pi)


# ---------------------------------------------------------------- rotations as float32 quaternions

def norm(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def quat_of_basis(xa, ya, za):
    """The unit quaternion (x, y, z, w) of the rotation whose columns are xa, ya, za."""
    m = [[xa[0], ya[0], za[0]], [xa[1], ya[1], za[1]], [xa[2], ya[2], za[2]]]
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = [(m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, 0.25 * s]
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        s = math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]) * 2
        q = [0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s]
    elif m[1][1] > m[2][2]:
        s = math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]) * 2
        q = [(m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s]
    else:
        s = math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]) * 2
        q = [(m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s, (m[1][0] - m[0][1]) / s]
    return [f32(x) for x in norm(q)]


def looking(d, up=(0.0, 1.0, 0.0)):
    """A node rotation that turns -Z to d, with +Y towards up."""
    f = norm(d)
    right = norm(cross(f, up))
    u = cross(right, f)
    return quat_of_basis(right, u, [-x for x in f])


# ---------------------------------------------------------------- the stage (examples/stage.toml)

def box(mn, mx, rotate_y=0.0, translate=(0.0, 0.0, 0.0)):
    """The 8 corners and 12 triangles of airlight's box_triangles (same corner order and quads)."""
    s, c = math.sin(math.radians(rotate_y)), math.cos(math.radians(rotate_y))
    corners = []
    for k in range(8):
        p = [mx[a] if k & (1 << a) else mn[a] for a in range(3)]
        q = [c * p[0] + s * p[2], p[1], -s * p[0] + c * p[2]]
        corners.append([f32(q[a] + translate[a]) for a in range(3)])
    quads = [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3], [0, 2, 3, 1], [4, 5, 7, 6]]
    tris = []
    for q in quads:
        tris += [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
    return corners, tris


def quad(p0, p1, p2, p3):
    return [[f32(x) for x in p] for p in (p0, p1, p2, p3)], [[0, 1, 2], [0, 2, 3]]


def uv_sphere(center, radius, seg=32, rings=16):
    v = [[f32(center[0]), f32(center[1] + radius), f32(center[2])]]
    for i in range(1, rings):
        th = math.pi * i / rings
        for j in range(seg):
            ph = 2 * math.pi * j / seg
            v.append([f32(center[0] + radius * math.sin(th) * math.cos(ph)),
                      f32(center[1] + radius * math.cos(th)),
                      f32(center[2] + radius * math.sin(th) * math.sin(ph))])
    v.append([f32(center[0]), f32(center[1] - radius), f32(center[2])])
    t = []
    for j in range(seg):
        t.append([0, 1 + (j + 1) % seg, 1 + j])
    for i in range(rings - 2):
        a, b = 1 + i * seg, 1 + (i + 1) * seg
        for j in range(seg):
            j1 = (j + 1) % seg
            t += [[a + j, a + j1, b + j1], [a + j, b + j1, b + j]]
    last = len(v) - 1
    a = 1 + (rings - 2) * seg
    for j in range(seg):
        t.append([last, a + j, a + (j + 1) % seg])
    return v, t


MESHES = [  # name, (vertices, triangles), albedo
    ("floor", quad([-30, 0, -30], [-30, 0, 7], [30, 0, 7], [30, 0, -30]), [0.25, 0.25, 0.25]),
    ("back_wall", quad([-30, 0, 7], [-30, 20, 7], [30, 20, 7], [30, 0, 7]), [0.30, 0.28, 0.32]),
    ("stage", box([-6.0, 0.0, -1.0], [6.0, 0.9, 6.0]), [0.35, 0.3, 0.25]),
    ("speaker_left", box([-6.5, 0.9, 0.0], [-5.3, 3.4, 1.2]), [0.08, 0.08, 0.08]),
    ("speaker_right", box([5.3, 0.9, 0.0], [6.5, 3.4, 1.2]), [0.08, 0.08, 0.08]),
    ("drum_riser", box([-1.0, 0.0, -0.6], [1.0, 0.5, 0.6], 20.0, (0.0, 0.9, 3.5)), [0.5, 0.12, 0.1]),
    ("mirror_ball", uv_sphere([0.0, 2.1, 3.5], 0.45), [0.8, 0.8, 0.8]),
]

LIGHTS = [  # name, position, direction, RGB intensity, inner, outer (degrees)
    ("red", [-4.0, 6.5, 1.5], [0.45, -1.0, 0.05], [900.0, 60.0, 40.0], 6.0, 11.0),
    ("green", [0.0, 7.0, 2.5], [0.0, -1.0, -0.15], [40.0, 700.0, 420.0], 8.0, 13.0),
    ("violet", [4.0, 6.5, 1.5], [-0.45, -1.0, 0.05], [420.0, 60.0, 900.0], 6.0, 11.0),
    ("wash", [0.0, 5.0, -7.0], [0.0, -0.45, 1.0], [160.0, 120.0, 80.0], 0.0, 40.0),
]

CAMERA = ([0.0, 3.2, -11.0], [0.0, 2.4, 2.0], 45.0, 960, 540)

MEDIUM = """[medium]                           # the stage's haze (examples/stage.toml)
sigma_s = [0.050, 0.052, 0.056]
sigma_t = [0.060, 0.062, 0.066]
phase   = { type = "hg", g = 0.55 }
"""
RENDER = """[render]
method = "auto"
tolerance = 1e-4
samples_per_pixel = 1
background = [0.0, 0.0, 0.0]
"""


def main():
    os.makedirs(os.path.join(OUT, "stage_meshes"), exist_ok=True)
    buf = bytearray()
    views, accessors, meshes, materials, nodes = [], [], [], [], []

    def view(data):
        while len(buf) % 4:
            buf.append(0)
        views.append({"buffer": 0, "byteOffset": len(buf), "byteLength": len(data)})
        buf.extend(data)
        return len(views) - 1

    set_children, rig_children = [], []
    for name, (v, t), albedo in MESHES:
        pv = view(b"".join(struct.pack("<3f", *p) for p in v))
        big = len(v) > 65535
        iv = view(b"".join(struct.pack("<3I" if big else "<3H", *tri) for tri in t))
        accessors.append({"bufferView": pv, "componentType": 5126, "count": len(v), "type": "VEC3",
                          "min": [min(p[a] for p in v) for a in range(3)],
                          "max": [max(p[a] for p in v) for a in range(3)]})
        accessors.append({"bufferView": iv, "componentType": 5125 if big else 5123, "count": 3 * len(t),
                          "type": "SCALAR"})
        materials.append({"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": [f32(a) for a in albedo] + [1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}})
        meshes.append({"name": name, "primitives": [{"attributes": {"POSITION": len(accessors) - 2},
                                                       "indices": len(accessors) - 1,
                                                       "material": len(materials) - 1, "mode": 4}]})
        nodes.append({"name": name, "mesh": len(meshes) - 1})
        set_children.append(len(nodes) - 1)

    lights = []
    toml_lights = []
    for name, pos, d, rgb, inner, outer in LIGHTS:
        i = f32(max(rgb))
        color = [f32(c / max(rgb)) for c in rgb]
        inner_r, outer_r = f32(math.radians(inner)), f32(math.radians(outer))
        spot = {"outerConeAngle": outer_r}
        if inner_r > 0:
            spot["innerConeAngle"] = inner_r
        lights.append({"name": name, "type": "spot", "color": color, "intensity": i, "spot": spot})
        t = [f32(x) for x in pos]
        q = looking(d)
        nodes.append({"name": name + "_lamp", "translation": t, "rotation": q,
                      "extensions": {"KHR_lights_punctual": {"light": len(lights) - 1}}})
        rig_children.append(len(nodes) - 1)
        none = trs([0.0] * 3, [0.0, 0.0, 0.0, 1.0], [1.0] * 3)  # the hall and rig nodes
        m = mul(mul(mul(IDENTITY, none), none), trs(t, q, [1.0] * 3))
        toml_lights.append((name, apply(m, [0.0] * 3, 1.0), apply(m, [0.0, 0.0, -1.0], 0.0),
                            [c * i * 1.0 for c in color], degrees(inner_r), degrees(outer_r)))

    (cp, cl, fov, w, h) = CAMERA
    ct = [f32(x) for x in cp]
    cq = looking([cl[a] - cp[a] for a in range(3)])
    yfov = f32(math.radians(fov))
    nodes.append({"name": "front_of_house", "camera": 0, "translation": ct, "rotation": cq})
    cam_node = len(nodes) - 1
    nodes.append({"name": "set", "children": set_children})
    nodes.append({"name": "rig", "children": rig_children})
    nodes.append({"name": "hall", "children": [len(nodes) - 2, len(nodes) - 1, cam_node]})
    m = mul(mul(IDENTITY, trs([0.0] * 3, [0.0, 0.0, 0.0, 1.0], [1.0] * 3)), trs(ct, cq, [1.0] * 3))
    c_pos, c_fwd, c_up = apply(m, [0.0] * 3, 1.0), apply(m, [0.0, 0.0, -1.0], 0.0), apply(m, [0.0, 1.0, 0.0], 0.0)
    c_look = [c_pos[a] + c_fwd[a] for a in range(3)]

    doc = {
        "asset": {"version": "2.0", "generator": "airlight examples/generators/stage_gltf.py"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": lights}},
        "scene": 0,
        "scenes": [{"name": "concert stage", "nodes": [len(nodes) - 1]}],
        "nodes": nodes,
        "cameras": [{"name": "front_of_house", "type": "perspective",
                     "perspective": {"yfov": yfov, "aspectRatio": f32(w / h), "znear": 0.1}}],
        "materials": materials,
        "meshes": meshes,
        "accessors": accessors,
        "bufferViews": views,
    }
    while len(buf) % 4:
        buf.append(0)
    with open(os.path.join(OUT, "stage.bin"), "wb") as f:
        f.write(buf)
    d = dict(doc, buffers=[{"byteLength": len(buf), "uri": "stage.bin"}])
    with open(os.path.join(OUT, "stage.gltf"), "w") as f:
        json.dump(d, f, indent=1)
        f.write("\n")
    j = json.dumps(dict(doc, buffers=[{"byteLength": len(buf)}]), separators=(",", ":")).encode()
    j += b" " * (-len(j) % 4)
    glb = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(j) + 8 + len(buf))
    glb += struct.pack("<I4s", len(j), b"JSON") + j + struct.pack("<I4s", len(buf), b"BIN\0") + bytes(buf)
    with open(os.path.join(OUT, "stage.glb"), "wb") as f:
        f.write(glb)

    head = "# Generated by examples/generators/stage_gltf.py (edit that, not this).\n"
    with open(os.path.join(OUT, "stage.toml"), "w") as f:
        f.write(head + "# The concert stage as glTF (geometry, lights, camera from stage.glb), with the\n"
                "# stage's haze and render settings: glTF has no fog (conventions.md section 7).\n\n"
                'gltf = "stage.glb"\n\n' + MEDIUM + "\n" + RENDER)
    out = [head + "# The TOML copy of stage.glb: the same camera, lights and triangle meshes, number\n"
           "# for number, so that it renders the same image (crates/airlight-scene/tests/gltf_stage.rs).\n\n"
           "[camera]\n"
           f"position = {vec(c_pos)}\nlook_at  = {vec(c_look)}\nup       = {vec(c_up)}\n"
           f"fov_y    = {r(degrees(yfov))}\nwidth    = {w}\nheight   = {h}\n\n" + MEDIUM]
    for name, p, dd, rgb, ai, ao in toml_lights:
        out.append(f'\n[[lights]]                         # {name}\ntype = "spot"\nposition  = {vec(p)}\n'
                   f"direction = {vec(dd)}\nintensity = {vec(rgb)}\n"
                   f'profile   = {{ type = "cone", inner_angle = {r(ai)}, outer_angle = {r(ao)} }}\n')
    for name, (v, t), albedo in MESHES:
        with open(os.path.join(OUT, "stage_meshes", name + ".obj"), "w") as f:
            f.write(f"# {name} of the glTF stage; generated by examples/generators/stage_gltf.py\n")
            for p in v:
                f.write("v " + " ".join(r(x) for x in p) + "\n")
            for tri in t:
                f.write("f " + " ".join(str(k + 1) for k in tri) + "\n")
        out.append(f'\n[[objects]]\ntype   = "mesh"\npath   = "stage_meshes/{name}.obj"\n'
                   f"albedo = {vec([f32(a) for a in albedo])}\n")
    out.append("\n" + RENDER)
    with open(os.path.join(OUT, "stage_meshes.toml"), "w") as f:
        f.write("".join(out))


if __name__ == "__main__":
    main()
