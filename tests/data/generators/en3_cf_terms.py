#!/usr/bin/env python3
"""The continued fraction of e^u E_n(u) for n = 1, 2, 3 with the term counts
of ei_table.rs's CF_TERMS (chosen for n = 1): how many more terms n = 2 and
n = 3 need for a truncation error below 1e-17 relative (mpmath, 40 digits), at
each row's lower radius (where the row's count is smallest for its |u|),
nine angles in each of the row's two angle classes. The fraction, DLMF 8.19.17
contracted: 1/(u+n - 1 n/(u+n+2 - 2 (n+1)/(u+n+4 - ...))), a_k = -(k-1)(n+k-2).

Output (2026-12-22): n = 1 none more, n = 2 at most 2 more, n = 3 at most 3 more
(the widest angles at the smallest radii); e123_scaled in special/ei.rs uses
CF_TERMS + 3 for n = 3.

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
for n in (1,2,3):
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
                    if abs(cf(u,n,N+extra)/e-1) < 1e-17: break
                w = max(w, extra)
        worst[(r,side)] = w
  print(n, [worst[(r,0)] for r,_,_ in TERMS], [worst[(r,1)] for r,_,_ in TERMS])
