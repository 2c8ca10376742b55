#!/usr/bin/env python3
"""Reference air-light with volumetric shadows (conventions.md sections 1 and 6)
for eval queries with occluders: tests/data/shadowed_airlight.jsonl.

Independent of the Rust code: the visibility V(p(t), l) is decided by plain
segment tests in mpmath (the segment from p(t) to the light against a ball,
a plane, an axis-aligned box, a triangle), its changes along the ray are
found by a dense scan and bisected to 1e-25, and the air-light

    L = Int over lit t of sigma_s e^{-sigma_t (t - t_min)} p(mu) e^{-sigma_t r} / r^2 dt,
    r = |p(t) - l|, mu = -(p(t) - l).d / r  (point light, unit intensity)

is integrated by mpmath's tanh-sinh quadrature with breakpoints at every
interval end and at the foot of the perpendicular from the light. A case is
kept only when two scans (4001 and 9973 samples) find the same interval ends
and two subdivisions of the integral agree to 1e-20 relative.

Run: python3 tests/data/generators/shadowed_airlight.py > tests/data/shadowed_airlight.jsonl
"""
import json
import random

import mpmath as mp

mp.mp.dps = 34


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def blocks(occ, p, l):
    """True when the closed segment p -> l meets the occluder."""
    d = sub(l, p)
    kind = occ["type"]
    if kind == "sphere":
        c, r = [mp.mpf(x) for x in occ["center"]], mp.mpf(occ["radius"])
        s = dot(sub(c, p), d) / dot(d, d)
        s = min(max(s, 0), 1)
        q = [p[i] + s * d[i] for i in range(3)]
        return dot(sub(q, c), sub(q, c)) <= r * r
    if kind == "plane":
        x0, n = [mp.mpf(x) for x in occ["point"]], [mp.mpf(x) for x in occ["normal"]]
        a, b = dot(n, sub(p, x0)), dot(n, sub(l, x0))
        return a * b <= 0
    if kind == "box":
        lo, hi = [mp.mpf(x) for x in occ["min"]], [mp.mpf(x) for x in occ["max"]]
        s0, s1 = mp.mpf(0), mp.mpf(1)
        for i in range(3):
            if d[i] == 0:
                if p[i] < lo[i] or p[i] > hi[i]:
                    return False
                continue
            u, v = (lo[i] - p[i]) / d[i], (hi[i] - p[i]) / d[i]
            s0, s1 = max(s0, min(u, v)), min(s1, max(u, v))
        return s0 <= s1
    if kind == "triangles":
        for tri in occ["vertices"]:
            v0, v1, v2 = [[mp.mpf(x) for x in v] for v in tri]
            e1, e2 = sub(v1, v0), sub(v2, v0)
            h = cross(d, e2)
            det = dot(e1, h)
            if det == 0:
                continue
            w = sub(p, v0)
            u = dot(w, h) / det
            qv = cross(w, e1)
            v = dot(d, qv) / det
            s = dot(e2, qv) / det
            if u >= 0 and v >= 0 and u + v <= 1 and 0 <= s <= 1:
                return True
        return False
    raise ValueError(kind)


def visible(q, t):
    o, d, l = q["_o"], q["_d"], q["_l"]
    p = [o[i] + t * d[i] for i in range(3)]
    return not any(blocks(oc, p, l) for oc in q["occluders"])


def changes(q, n):
    """The parameters where V changes, by a scan of n samples and bisection."""
    t0, t1 = q["_t0"], q["_t1"]
    ts = [t0 + (t1 - t0) * k / (n - 1) for k in range(n)]
    vs = [visible(q, t) for t in ts]
    out = []
    for k in range(n - 1):
        if vs[k] != vs[k + 1]:
            a, b = ts[k], ts[k + 1]
            while b - a > mp.mpf(10) ** -25:
                m = (a + b) / 2
                if visible(q, m) == vs[k]:
                    a = m
                else:
                    b = m
            out.append((a + b) / 2)
    return vs[0], out


def phase(q, mu):
    ph = q["medium"].get("phase", {"type": "isotropic"})
    if ph["type"] == "isotropic":
        return 1 / (4 * mp.pi)
    g = mp.mpf(ph["g"])
    return (1 - g * g) / (4 * mp.pi * (1 + g * g - 2 * g * mu) ** mp.mpf(1.5))


def integrand(q, t):
    o, d, l = q["_o"], q["_d"], q["_l"]
    ss, st = mp.mpf(q["medium"]["sigma_s"]), mp.mpf(q["medium"]["sigma_t"])
    w = [o[i] + t * d[i] - l[i] for i in range(3)]
    r = mp.sqrt(dot(w, w))
    mu = -dot(w, d) / r
    return ss * mp.exp(-st * (t - q["_t0"])) * phase(q, mu) * mp.exp(-st * r) / (r * r)


def airlight(q, lit, extra):
    foot = dot(sub(q["_l"], q["_o"]), q["_d"])
    total = mp.mpf(0)
    for a, b in lit:
        pts = [a] + sorted(x for x in [foot] + extra if a < x < b) + [b]
        total += mp.quad(lambda t: integrand(q, t), pts)
    return total


def case(rng, kinds, phase_spec):
    o = [rng.uniform(-10, -7), rng.uniform(-1.5, 0.5), rng.uniform(-1.5, 1.5)]
    target = [rng.uniform(7, 10), rng.uniform(-1.5, 0.5), rng.uniform(-1.5, 1.5)]
    dn = [target[i] - o[i] for i in range(3)]
    n = sum(x * x for x in dn) ** 0.5
    d = [x / n for x in dn]
    l = [rng.uniform(-2, 2), rng.uniform(4, 6), rng.uniform(-1, 1)]
    occ = []
    for kind in kinds:
        # somewhere between the light and a point of the ray
        s = rng.uniform(0.3, 0.7)
        t = rng.uniform(4, n - 4)
        p = [o[i] + t * d[i] for i in range(3)]
        c = [round(l[i] + s * (p[i] - l[i]), 3) for i in range(3)]
        if kind == "sphere":
            occ.append({"type": "sphere", "center": c, "radius": round(rng.uniform(0.3, 0.9), 3)})
        elif kind == "box":
            h = [round(rng.uniform(0.2, 0.8), 3) for _ in range(3)]
            occ.append({"type": "box", "min": [c[i] - h[i] for i in range(3)], "max": [c[i] + h[i] for i in range(3)]})
        elif kind == "triangles":
            tri = [[round(c[i] + rng.uniform(-1.2, 1.2), 3) for i in range(3)] for _ in range(3)]
            occ.append({"type": "triangles", "vertices": [tri]})
        elif kind == "plane":
            # a tilted wall the ray passes through: what lies beyond it is dark
            x0 = [round(o[i] + rng.uniform(0.4, 0.7) * n * d[i], 3) for i in range(3)]
            nrm = [1.0, round(rng.uniform(-0.3, 0.3), 3), round(rng.uniform(-0.3, 0.3), 3)]
            occ.append({"type": "plane", "point": x0, "normal": nrm})
    ss = round(rng.uniform(0.02, 0.3), 4)
    st = round(ss / rng.uniform(0.5, 0.95), 4)
    medium = {"sigma_s": ss, "sigma_t": st}
    if phase_spec is not None:
        medium["phase"] = phase_spec
    t_max = round(n, 3)
    q = {
        "ray": {"origin": [round(x, 4) for x in o], "direction": [round(x, 6) for x in d], "t_min": 0, "t_max": t_max},
        "medium": medium,
        "light": {"type": "point", "position": [round(x, 3) for x in l], "intensity": 1},
        "occluders": occ,
    }
    dd = [mp.mpf(x) for x in q["ray"]["direction"]]
    nd = mp.sqrt(dot(dd, dd))
    q["_o"] = [mp.mpf(x) for x in q["ray"]["origin"]]
    q["_d"] = [x / nd for x in dd]  # the core normalises the direction
    q["_l"] = [mp.mpf(x) for x in q["light"]["position"]]
    q["_t0"], q["_t1"] = mp.mpf(0), mp.mpf(t_max)
    return q


def lit_spans(q, first_visible, ch):
    ends = [q["_t0"]] + ch + [q["_t1"]]
    out = []
    for k in range(len(ends) - 1):
        if (k % 2 == 0) == first_visible:
            out.append((ends[k], ends[k + 1]))
    return out


def main():
    rng = random.Random(11)
    plans = [
        ["sphere"], ["sphere"], ["box"], ["box"], ["triangles"], ["triangles"], ["plane"],
        ["sphere", "box"], ["sphere", "triangles"], ["box", "triangles", "sphere"], ["plane", "sphere"],
    ]
    phases = [None, {"type": "hg", "g": 0.6}]
    for rep in range(2):
        for kinds in plans:
            ph = phases[rep]
            for _ in range(20):
                q = case(rng, kinds, ph)
                v1, c1 = changes(q, 4001)
                v2, c2 = changes(q, 9973)
                if v1 != v2 or len(c1) != len(c2) or any(abs(a - b) > mp.mpf(10) ** -20 for a, b in zip(c1, c2)):
                    continue
                if not c1:
                    continue  # the shadow missed the ray: draw again
                lit = lit_spans(q, v1, c1)
                a = airlight(q, lit, [])
                mids = [(x + y) / 2 for x, y in lit]
                b = airlight(q, lit, mids)
                if abs(a - b) > mp.mpf(10) ** -20 * abs(a):
                    continue
                open_ = airlight(q, [(q["_t0"], q["_t1"])], [])
                out = {k: v for k, v in q.items() if not k.startswith("_")}
                out["ref"] = mp.nstr(a, 20)
                out["unshadowed"] = mp.nstr(open_, 20)
                out["category"] = "+".join(kinds) + ("" if ph is None else "+hg")
                print(json.dumps(out))
                break


if __name__ == "__main__":
    main()
