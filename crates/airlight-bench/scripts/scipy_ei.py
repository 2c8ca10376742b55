#!/usr/bin/env python3
"""Times scipy.special.exp1 (complex E1) and expi (complex Ei) on the points of
a file (one `re im` line per point, the E1 argument u; expi is timed at -u),
for crates/airlight-bench/examples/ei_speed.rs, which compares them with
airlight-core's in the same run.

Per point: a numpy array holding `REPS` copies of it, the best of `BATCHES`
timed calls, divided by `REPS` (so Python's call overhead is spread out and
what is left is scipy's per-element cost). Also the whole array of points
at once (the "stream"), best of `BATCHES`. Prints one JSON object:
{"exp1": [ns per point...], "expi": [...], "exp1_stream": ns, "expi_stream": ns,
"scipy": version}.
"""
import json, sys, time
import numpy as np
import scipy
import scipy.special as sp

REPS = 1000
BATCHES = 5


def best(f, a):
    t = float('inf')
    for _ in range(BATCHES):
        t0 = time.perf_counter_ns()
        f(a)
        t = min(t, time.perf_counter_ns() - t0)
    return t


def main():
    pts = np.array([complex(float(a), float(b)) for a, b in (l.split() for l in open(sys.argv[1]) if l.strip())])
    out = {"scipy": scipy.__version__, "exp1": [], "expi": []}
    for u in pts:
        a = np.full(REPS, u, dtype=complex)
        out["exp1"].append(best(sp.exp1, a) / REPS)
        out["expi"].append(best(sp.expi, -a) / REPS)
    out["exp1_stream"] = best(sp.exp1, pts) / len(pts)
    out["expi_stream"] = best(sp.expi, -pts) / len(pts)
    print(json.dumps(out))


if __name__ == '__main__':
    main()
