#!/usr/bin/env python3
"""Generates ../ei_regions.jsonl: reference values of the complex exponential
integral at and around every region boundary of crates/airlight-core/src/special/ei.rs
and along the method's lines, with mpmath at 40 digits (values written with 20
significant digits).

One point a line: {"set": name, "z": [re, im], "ei": [re, im] or null,
"e1s": [re, im]} with `ei` = Ei(z) (principal value; null on the negative real
axis, where the side is the sign of a zero that mpmath does not carry) and
`e1s` = e^u E1(u) at u = -z (the scaled E1 the evaluators call). Inputs are
f64 numbers (written with repr, exact). The sets (u = -z, the E1 argument):

- series_edge: |u| = 1 and the edges of the series' term-count bins, 0.999999 to
  1.000001 times, all angles;
- table_edge: |u| = e^2.25 (outer edge of the Taylor table), inner cell edges
  (ln|u| = k/4, t = Im u/(Re u + |Im u|) = j/10) and cell corners, both half-planes;
- axis: u on and next to the imaginary axis (Re u = 0, +-1e-300, +-1e-9 |u|);
- cf_edge: the continued fraction's |u| bins and its angle classes (arg u = pi/4);
- far: |u| from 300 to 1e3 at all angles, and 2^20 (the asymptotic switch), 1e7;
- left: the regions of Re z > 0 (u in the left half-plane): |z| = 2, |z| = 40, the
  wedge Im(z)^2 = 5 Re z, the root disc |z - x0| = 0.08, and within 5e-4 of the root;
- v_line, w_line: z = -H(v + i), v in (0, 1], and z = H/w + iH, w in [-1, 0),
  H log-uniform over 1e-9 to 1e3 (fixed seed).

Run: python3 tests/data/generators/ei_regions.py  (needs mpmath; about a minute).
"""
import json, math, os, random
import mpmath as mp

mp.mp.dps = 40
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'ei_regions.jsonl')
X0 = 0.37250741078136663
rows = []


def s22(x):
    return mp.nstr(x, 20) if x != 0 else '0'


def add(name, zr, zi):
    zr, zi = float(zr), float(zi)
    if not (math.isfinite(zr) and math.isfinite(zi)) or (zr == 0 and zi == 0):
        return
    z = mp.mpc(zr, zi)
    u = -z
    e1s = mp.exp(u) * mp.e1(u)
    if zi == 0 and zr < 0:
        ei = None
    else:
        ei = mp.ei(z)
        ei = [s22(ei.real), s22(ei.imag)]
    rows.append({"set": name, "z": [zr, zi], "ei": ei, "e1s": [s22(e1s.real), s22(e1s.imag)]})


def u_polar(name, r, th):
    # z = -u
    add(name, -r * math.cos(th), -r * math.sin(th))


angles = [math.pi * k / 24 for k in range(-24, 25)]
# series bins (see ei_table.rs, SERIES_TERMS) and |u| = 1
for r in [1 / 1024, 1 / 256, 1 / 64, 1 / 16, 1 / 8, 0.25, 0.5, 0.75, 1.0]:
    for f in [0.999999, 1.0, 1.000001]:
        for th in angles[::2]:
            u_polar('series_edge', r * f, th)
# the Taylor table
RT = math.exp(2.25)
for f in [0.9999999, 1.0, 1.0000001]:
    for th in [math.pi * k / 32 for k in range(-16, 17)]:
        u_polar('table_edge', RT * f, th)
for i in range(0, 10):
    for j in range(0, 11):
        t = j / 10
        for d in [-1e-9, 1e-9]:
            r = math.exp(0.25 * i + d)
            if r <= 1:
                r = 1.0000001
            th = math.atan2(t, 1 - t)
            for sign in [1, -1]:
                u_polar('table_edge', r, sign * min(th + d, math.pi / 2))
        # cell middles
        if i < 9 and j < 10:
            r = math.exp(0.25 * (i + 0.5))
            tm = (j + 0.5) / 10
            u_polar('table_edge', r, math.atan2(tm, 1 - tm))
# the imaginary axis of u
for k in range(-36, 13):
    y = 10 ** (k / 4)
    for re in [0.0, 1e-300, -1e-300, 1e-9 * y, -1e-9 * y]:
        for sign in [1, -1]:
            add('axis', -re, -sign * y)
# the continued fraction's bins
for r in [RT, 10.5, 12, 14, 16, 19, 23, 28, 35, 45, 60, 80, 110, 160, 250, 400, 700, 1200, 2500, 6000]:
    for f in [0.9999999, 1.0000001]:
        for th in [math.pi * k / 16 for k in range(-8, 9)] + [math.pi / 4 - 1e-9, math.pi / 4 + 1e-9, -math.pi / 4 + 1e-9]:
            u_polar('cf_edge', r * f, th)
# far
for r in [300, 500, 800, 999.9, 1000, 2.0 ** 20 * 0.9999999, 2.0 ** 20, 1e7]:
    for th in [math.pi * k / 48 for k in range(-48, 49)]:
        if r < 2000 or abs(th) <= math.pi / 2:
            u_polar('far', r, th)
# the left half-plane of u (Re z > 0): the unchanged regions' edges
for f in [0.999999, 1.000001]:
    for th in [math.pi * k / 24 for k in range(-11, 12)]:
        add('left', 2 * f * math.cos(th), 2 * f * math.sin(th))
        add('left', 40 * f * math.cos(th), 40 * f * math.sin(th))
for x in [3, 5, 10, 20, 30, 39]:
    y = math.sqrt(5 * x)
    for f in [0.999999, 1.000001]:
        add('left', x, y * f)
        add('left', x, -y * f)
for th in [math.pi * k / 12 for k in range(-12, 12)]:
    for f in [0.999999, 1.000001]:
        add('left', X0 + 0.08 * f * math.cos(th), 0.08 * f * math.sin(th))
for k in range(-40, 41):
    d = 5e-4 * k / 40
    add('left', X0 + d, 0.0)
    add('left', X0 + d, 1e-4 * k / 40 + 1e-20)
for k in range(1, 16):
    add('left', X0 * (1 + 2.0 ** -(k * 3)), 0.0)
    add('left', X0 * (1 - 2.0 ** -(k * 3)), 0.0)
# the method's lines
rnd = random.Random(20261216)
for _ in range(300):
    h = 10 ** rnd.uniform(-9, 3)
    v = 1 - rnd.random()  # (0, 1]
    add('v_line', -h * v, -h)
    w = -(1 - rnd.random())  # [-1, 0)
    add('w_line', h / w, h)
with open(OUT, 'w') as f:
    for r in rows:
        f.write(json.dumps(r) + '\n')
print(len(rows), 'points')
