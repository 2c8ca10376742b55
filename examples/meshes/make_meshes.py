#!/usr/bin/env python3
"""Writes the small OBJ meshes of the example scenes (run from this folder).

bench.obj      a park bench: slatted seat and back, two cast-iron side frames,
               1.8 m long (x), seat at 0.45 m, centred on the origin, front -z.
lighthouse.obj a tapered tower (radius 2.2 m at the base, 1.4 m at the top,
               16 m high) with a gallery disc and a lantern drum on top.
"""
import math


class Obj:
    def __init__(self):
        self.v, self.f = [], []

    def vert(self, p):
        self.v.append(p)
        return len(self.v)

    def quad(self, a, b, c, d):
        self.f.append((a, b, c, d))

    def box(self, lo, hi, rot_x=0.0, pivot=(0, 0, 0)):
        """An axis-aligned box, optionally tilted by rot_x degrees about the
        x axis through pivot (for the backrest)."""
        s, c = math.sin(math.radians(rot_x)), math.cos(math.radians(rot_x))
        ids = []
        for k in range(8):
            p = [hi[0] if k & 1 else lo[0], hi[1] if k & 2 else lo[1], hi[2] if k & 4 else lo[2]]
            y, z = p[1] - pivot[1], p[2] - pivot[2]
            p[1], p[2] = pivot[1] + c * y - s * z, pivot[2] + s * y + c * z
            ids.append(self.vert(p))
        for q in ((0, 4, 6, 2), (1, 3, 7, 5), (0, 1, 5, 4), (2, 6, 7, 3), (0, 2, 3, 1), (4, 5, 7, 6)):
            self.quad(*(ids[i] for i in q))

    def frustum(self, y0, y1, r0, r1, n=32, caps=True):
        """A closed (or open) truncated cone about the y axis."""
        lo = [self.vert((r0 * math.cos(2 * math.pi * k / n), y0, r0 * math.sin(2 * math.pi * k / n))) for k in range(n)]
        hi = [self.vert((r1 * math.cos(2 * math.pi * k / n), y1, r1 * math.sin(2 * math.pi * k / n))) for k in range(n)]
        for k in range(n):
            j = (k + 1) % n
            self.quad(lo[k], hi[k], hi[j], lo[j])
        if caps:
            cb, ct = self.vert((0, y0, 0)), self.vert((0, y1, 0))
            for k in range(n):
                j = (k + 1) % n
                self.f.append((cb, lo[j], lo[k]))
                self.f.append((ct, hi[k], hi[j]))

    def write(self, path, header):
        with open(path, "w") as out:
            out.write(f"# {header}\n# written by make_meshes.py\n")
            for p in self.v:
                out.write("v %.5f %.5f %.5f\n" % tuple(p))
            for f in self.f:
                out.write("f " + " ".join(str(i) for i in f) + "\n")


def bench():
    o = Obj()
    half = 0.9
    for k in range(5):  # seat slats along x
        z0 = -0.22 + k * 0.095
        o.box((-half, 0.42, z0), (half, 0.45, z0 + 0.07))
    for k in range(3):  # back slats, tilted back by 12 degrees
        y0 = 0.55 + k * 0.13
        o.box((-half, y0, 0.24), (half, y0 + 0.09, 0.27), rot_x=-12.0, pivot=(0, 0.45, 0.25))
    for x in (-0.8, 0.75):  # side frames: legs, seat rail, back post
        o.box((x, 0.0, -0.25), (x + 0.05, 0.42, -0.2))
        o.box((x, 0.0, 0.2), (x + 0.05, 0.42, 0.25))
        o.box((x, 0.38, -0.25), (x + 0.05, 0.42, 0.25))
        o.box((x, 0.42, 0.22), (x + 0.05, 0.95, 0.27), rot_x=-12.0, pivot=(0, 0.45, 0.25))
    o.write("bench.obj", "park bench, metres, seat front towards -z")


def lighthouse():
    o = Obj()
    o.frustum(0.0, 16.0, 2.2, 1.4, n=48)  # tower
    o.frustum(16.0, 16.3, 2.1, 2.1, n=48)  # gallery
    o.frustum(16.3, 16.4, 0.9, 0.9, n=48)  # lantern base (the lantern glass is left open)
    o.frustum(17.9, 18.3, 1.0, 0.2, n=48)  # lantern roof
    o.write("lighthouse.obj", "lighthouse tower, metres, base at the origin")


if __name__ == "__main__":
    bench()
    lighthouse()
