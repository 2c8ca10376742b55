#!/usr/bin/env python3
"""Generates ../en_scaled.jsonl: reference values of the scaled generalised
exponential integrals S_n(u) = e^u E_n(u), n = 1, 2, 3, for Re u >= 0 (the
closed form's arguments u = H (v + i), and the regions of
`airlight_core::special::e123_scaled`), with mpmath at 40 digits (values
written with 20 significant digits).

One point a line: {"set": name, "u": [re, im], "s1": [re, im], "s2": [re, im],
"s3": [re, im]}. Inputs are f64 numbers (written with repr, exact). The sets:

- line: u = H (v + i), H log-uniform over 1e-9 to 1e3, v log-uniform over
  1e-6 to 1e6 (fixed seed);
- edge: |u| = 9.487735836358526 (where e123_scaled switches from the upward
  recurrence on E1 to the continued fraction of E3), 1 -+ 1e-12 and 1 -+ 1e-6
  times, angles 0 to pi/2 and a few below the real axis;
- cf_rows: the lower radius of every row of the continued fraction's term
  table (CF_TERMS in ei_table.rs), at angles 0 to pi/2 and pi/4 -+ 1e-9;
- far: |u| = 2^20 -+ (the asymptotic switch), 1e7, 1e9, 1e12, all angles;
- small: |u| from 1e-12 to 9 at angles 0 to pi/2, and the imaginary axis.

Run: python3 tests/data/generators/en_scaled.py  (needs mpmath; about a minute).
"""
import json, math, os, random
import mpmath as mp

mp.mp.dps = 40
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'en_scaled.jsonl')
R_SWITCH = 9.487735836358526
CF_ROWS = [9.487735836358526, 10.5, 12.0, 14.0, 16.0, 19.0, 23.0, 28.0, 35.0, 45.0, 60.0, 80.0,
           110.0, 160.0, 250.0, 400.0, 700.0, 1200.0, 2500.0, 6000.0]
rows = []


def s20(x):
    return mp.nstr(x, 20) if x != 0 else '0'


def add(name, ur, ui):
    ur, ui = float(ur), float(ui)
    if not (math.isfinite(ur) and math.isfinite(ui)) or (ur == 0 and ui == 0) or ur < 0:
        return
    u = mp.mpc(ur, ui)
    eu = mp.exp(u)
    row = {"set": name, "u": [ur, ui]}
    for n in (1, 2, 3):
        s = eu * mp.expint(n, u)
        row["s%d" % n] = [s20(s.real), s20(s.imag)]
    rows.append(row)


def polar(name, r, th):
    add(name, r * math.cos(th), r * math.sin(th))


quarter = [math.pi / 2 * k / 12 for k in range(13)]
rng = random.Random(20261222)
for _ in range(400):
    h = 10 ** rng.uniform(-9, 3)
    v = 10 ** rng.uniform(-6, 6)
    add("line", h * v, h)
for f in (1 - 1e-12, 1 + 1e-12, 1 - 1e-6, 1 + 1e-6):
    for th in quarter + [-0.3, -1.0, -math.pi / 2]:
        polar("edge", R_SWITCH * f, th)
for r in CF_ROWS:
    for th in quarter + [math.pi / 4 - 1e-9, math.pi / 4 + 1e-9]:
        polar("cf_rows", r * (1 + 1e-12), th)
for r in (2.0 ** 20 * (1 - 1e-12), 2.0 ** 20 * (1 + 1e-12), 1e7, 1e9, 1e12):
    for th in quarter:
        polar("far", r, th)
for k in range(25):
    r = 10 ** (-12 + k * (12 + math.log10(9)) / 24)
    for th in quarter:
        polar("small", r, th)

with open(OUT, 'w') as f:
    for row in rows:
        f.write(json.dumps(row) + '\n')
print(len(rows), 'points ->', OUT)
