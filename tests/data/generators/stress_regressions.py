#!/usr/bin/env python3
"""Reference values of the stress regression tests of issue 10's NaN estimates
(crates/airlight-core/tests/stress.rs, `regression_cos_power_zero_at_nu_0` and
`regression_thick_cos_power_no_ulp_split`; the 90 degree cones of
`regression_hemisphere_*`): the air-light of
docs/conventions.md section 1 by direct quadrature in t, mpmath at 40 digits,
two subdivisions that must agree. Isotropic phase, unit intensity, cos^e spot
(`e` a number) or glTF cone (`e = ("cone", inner_deg, outer_deg)`, cosines
exact: cos(deg) = sin(90 - deg) at 40 digits).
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
        if isinstance(e, tuple):
            rad = mp.pi / 180
            ci, co = mp.sin((90 - mp.mpf(e[1])) * rad), mp.sin((90 - mp.mpf(e[2])) * rad)
            sc = min(max((c - co) / (ci - co), mp.mpf(0)), mp.mpf(1))
            prof = sc * sc
        else:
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
# a 90 degree cone ("hemisphere"), axis perpendicular to the ray, light grazing
# its line: cos_l ~ 1e-9 (thin) and ~ 5e-14 (thick), s = cos_l near the edge
both("hemisphere thin [0, 0.001]",
     [0, 0, 0], [1, 0, 0], 0.0, 0.001, 0.00024134248362688232, 0.00024134248362688232,
     [-0.001, 1.0000000000000002e-12, 0], [0, -1, 0], ("cone", 0, 90),
     splits_a=[0.0005], splits_b=[0.0001, 0.0003, 0.0007])
for a, b in [(0.0, 0.0002962148300768212), (0.0002962148300768212, 0.001)]:
    both(f"hemisphere thin [{a}, {b}]",
         [0, 0, 0], [1, 0, 0], a, b, 0.00024134248362688232, 0.00024134248362688232,
         [-0.001, 1.0000000000000002e-12, 0], [0, -1, 0], ("cone", 0, 90),
         splits_a=[(a + b) / 2], splits_b=[a + (b - a) / 7, a + 3 * (b - a) / 7])
both("hemisphere thick unbounded",
     [0, 0, 0], [1, 0, 0], 0.0, inf, 1e6, 1e6,
     [-0.0005999999999999699, 3.000012015587496e-17, 0], [0, -1, 0], ("cone", 0, 90),
     splits_a=[k * 1e-7 for k in range(1, 60)], splits_b=[k * 1.3e-7 for k in range(1, 47)])
# cos^0.1, axis perpendicular to the ray (up to rounding), bounded ray, light 6.6e-8
# from the origin: adaptive at 1e-12 expanded [5e-10, 1] at nu = 0 past cos_l's zero
both("cos^0.1 perpendicular, bounded (seed 1)",
     [0, 0, 0], [0.0, 0.7713119235556877, -0.6364573171712499], 0.0, 66.82084273792425,
     1.4965390423495047e-11, 1.4965390423495047e-11,
     [-6.562388300946197e-8, -8.013576504612778e-9, -9.711518654235925e-9],
     [0.9820870303423612, 0.11992630108007693, 0.1453366682656958], 0.1,
     splits_a=[1e-7, 1e-6, 1e-4, 1e-2, 1], splits_b=[3e-7, 3e-5, 3e-3, 0.3, 3])
