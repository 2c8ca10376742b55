#!/usr/bin/env python3
"""Reference values of the stress regression tests of issue 10's NaN estimates
(crates/airlight-core/tests/stress.rs, `regression_cos_power_zero_at_nu_0` and
`regression_thick_cos_power_no_ulp_split`): the air-light of
docs/conventions.md section 1 by direct quadrature in t, mpmath at 40 digits,
two subdivisions that must agree. Isotropic phase, unit intensity, cos^e spot.
Prints one line per query; the values are pasted into the tests."""
import mpmath as mp

mp.mp.dps = 40


def airlight(o, d, t_min, t_max, sigma_s, sigma_t, l, a, e, splits):
    o, d, l, a = (mp.matrix([mp.mpf(x) for x in v]) for v in (o, d, l, a))
    d = d / mp.norm(d)
    a = a / mp.norm(a)

    def f(t):
        p = o + t * d - l
        r = mp.norm(p)
        c = (p.T * a)[0] / r
        prof = mp.power(c, e) if c > 0 else mp.mpf(0)
        return sigma_s * mp.exp(-sigma_t * ((t - t_min) + r)) * prof / (4 * mp.pi * r * r)

    pts = [mp.mpf(t_min)] + [mp.mpf(s) for s in splits] + [mp.inf if t_max == float("inf") else mp.mpf(t_max)]
    return mp.quad(f, pts, maxdegree=12)


def both(name, *args, splits_a, splits_b):
    va = airlight(*args, splits=splits_a)
    vb = airlight(*args, splits=splits_b)
    rel = abs(va - vb) / abs(va) if va != 0 else abs(vb)
    print(f"{name}: {mp.nstr(va, 20)}  (second subdivision {mp.nstr(vb, 20)}, rel {mp.nstr(rel, 3)})")


inf = float("inf")
# the axis perpendicular to the ray (d_el = 0): cos^e vanishes at nu = 0 (t -> inf)
# like (2 d_c nu)^e; light 1 below the line at its foot t = 0, axis towards it, cos_l = 1/r
for e in [0.5, 216.1, 10000.0]:
    for sigma, t_max in [(0.3, inf), (1e-6, inf)]:
        both(f"perpendicular e={e} sigma={sigma} t_max={t_max}",
             [0, 0, 0], [1, 0, 0], 0.0, t_max, sigma, sigma, [0, -1, 0], [0, 1, 0], e,
             splits_a=[0.01, 0.1, 1, 10, 100], splits_b=[0.003, 0.05, 0.5, 3, 30, 300])
# the stress property's shrunk failure: a thick medium where everything underflows in f64
both("thick cos^10000 (shrunk)",
     [0, 0, 0], [1, 0, 0], 0.0, 1000.0, 1.0, 1.0,
     [13.163045378509096, 313.9739900400002, -495.78013764953073],
     [0.9261610982945433, -0.20177396825934216, 0.31861086883332024], 10000.0,
     splits_a=[10 * k for k in range(1, 100)], splits_b=[1000 * k / 137 for k in range(1, 137)])
