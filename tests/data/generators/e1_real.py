#!/usr/bin/env python3
"""Generates ../e1_real.jsonl: E1(x) and e^x E1(x) for real x on a log grid
from 1e-10 to 700 plus the region edges, with mpmath at 40 digits.
Inputs are f64 numbers (written with repr, exactly representable)."""
import json, mpmath as mp
mp.mp.dps = 40
xs = sorted(set([10 ** (k / 8) for k in range(-80, 23)] + [0.5, 0.5000000000000001, 1.0, 2.0, 0.37250741078136663, 40.0, 700.0]))
with open(__file__.rsplit('/', 2)[0] + '/e1_real.jsonl', 'w') as f:
    for x in xs:
        e = mp.e1(mp.mpf(x))
        f.write(json.dumps({"x": x, "e1": mp.nstr(e, 25), "e1_scaled": mp.nstr(e * mp.exp(mp.mpf(x)), 25)}) + "\n")
