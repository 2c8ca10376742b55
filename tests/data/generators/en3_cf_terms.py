#!/usr/bin/env python3
"""The continued fraction of e^u E_n(u) for n = 1, 2, 3 with the term counts
of ei_table.rs's CF_TERMS (chosen for n = 1): how many more terms n = 2 and
n = 3 need for a truncation error below 1e-17 relative (mpmath, 40 digits), at
each row's lower radius (where the row's count is smallest for its |u|),
nine angles in each of the row's two angle classes. The fraction, DLMF 8.19.17
contracted: 1/(u+n - 1 n/(u+n+2 - 2 (n+1)/(u+n+4 - ...))), a_k = -(k-1)(n+k-2).

Output (2026-12-22): n = 1 none more, n = 2 at most 2 more, n = 3 at most 3 more
(the widest angles at the smallest radii); e123_scaled in special/ei.rs uses
CF_TERMS + 3 for n = 3. Then the same for the looser tables CF_TERMS_LOOSE
(truncation 1e-12 and 1e-9, n = 1 and 3): n = 3 needs at most 2 and 1 more,
and e123_scaled_to uses their counts + 3 as well.

Run: python3 tests/data/generators/en3_cf_terms.py  (needs mpmath; about a minute).
"""
import math
import mpmath as mp
mp.mp.dps = 40
TERMS = [(9.487735836358526, 20, 26),(10.5, 19, 24),(12.0, 17, 22),(14.0, 16, 19),(16.0, 14, 17),(19.0, 13, 15),(23.0, 12, 13),(28.0, 11, 12),(35.0, 10, 10),(45.0, 9, 9),(60.0, 8, 8),(80.0, 7, 7),(110.0, 7, 7),(160.0, 6, 6),(250.0, 6, 6),(400.0, 5, 5),(700.0, 5, 5),(1200.0, 5, 5),(2500.0, 4, 4),(6000.0, 4, 4)]
def cf(u, n, N):
    pa, a = mp.mpc(0), mp.mpc(1)
    pb, b = mp.mpc(1), u + n
    for k in range(2, N+1):
        bk = u + n + 2*(k-1); ak = -(k-1)*(n+k-2)
        a, pa = bk*a + ak*pa, a
        b, pb = bk*b + ak*pb, b
    return a/b
def exact(u, n):
    return mp.exp(u)*mp.expint(n, u)
LOOSE = [(1e-12, [(9.487735836358526, 12, 15), (10.5, 11, 14), (12.0, 11, 13), (14.0, 10, 11), (16.0, 9, 10), (19.0, 8, 9), (23.0, 8, 8), (28.0, 7, 8), (35.0, 7, 7), (45.0, 6, 6), (60.0, 6, 6), (80.0, 5, 5), (110.0, 5, 5), (160.0, 5, 5), (250.0, 4, 4), (400.0, 4, 4), (700.0, 4, 4), (1200.0, 4, 4), (2500.0, 3, 3), (6000.0, 3, 3)]),
         (1e-9, [(9.487735836358526, 8, 10), (10.5, 8, 9), (12.0, 7, 8), (14.0, 7, 8), (16.0, 7, 7), (19.0, 6, 7), (23.0, 6, 6), (28.0, 5, 6), (35.0, 5, 5), (45.0, 5, 5), (60.0, 4, 4), (80.0, 4, 4), (110.0, 4, 4), (160.0, 4, 4), (250.0, 3, 4), (400.0, 3, 3), (700.0, 3, 3), (1200.0, 3, 3), (2500.0, 3, 3), (6000.0, 3, 3)])]
def extra_terms(TERMS, level, ns):
 for n in ns:
  worst = {}
  for i,(r,n0,n1) in enumerate(TERMS):
    rhi = TERMS[i+1][0] if i+1 < len(TERMS) else 2**20
    for side,(lo,hi,N) in enumerate([(0,math.pi/4,n0),(math.pi/4,math.pi/2,n1)]):
        w = 0
        for rr in (r, (r*rhi)**0.5*0+r*1.0000001, ):
            for t in [lo + (hi-lo)*j/8 for j in range(9)]:
                u = mp.mpc(rr*math.cos(t), rr*math.sin(t))
                e = exact(u,n)
                for extra in range(0,12):
                    if abs(cf(u,n,N+extra)/e-1) < level: break
                w = max(w, extra)
        worst[(r,side)] = w
  print(level, n, [worst[(r,0)] for r,_,_ in TERMS], [worst[(r,1)] for r,_,_ in TERMS])
extra_terms(TERMS, 1e-17, (1, 2, 3))
for level, table in LOOSE:
    extra_terms(table, level, (1, 3))
