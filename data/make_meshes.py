#!/usr/bin/env python3
"""Writes the generated example meshes of data/meshes/ (used by data/scenes/brushed_metal.json):

  torus.off    a torus about the y axis, major radius 1, tube radius 0.32, 72 x 36 vertices (quads as two
               triangles), faces outward
  platter.off  a closed disk-like cylinder about the y axis, radius 1, y from 0 to 0.08: a fan cap at each end and
               a ring of side quads, 128 segments; faces outward (with crease_angle < 90 the rim stays sharp)

Deterministic (the same bytes on every run): python3 data/make_meshes.py
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def write_off(name, comment, verts, tris, outward):
    # Every triangle's normal (p1 - p0) x (p2 - p0) must point to the outside: checked, never assumed.
    for t in tris:
        n = cross(sub(verts[t[1]], verts[t[0]]), sub(verts[t[2]], verts[t[0]]))
        assert dot(n, outward(t)) > 0.0, (name, t)
    path = os.path.join(HERE, "meshes", name)
    with open(path, "w") as f:
        f.write("OFF\n# %s\n%d %d 0\n" % (comment, len(verts), len(tris)))
        for v in verts:
            f.write("%.7g %.7g %.7g\n" % v)
        for t in tris:
            f.write("3 %d %d %d\n" % t)
    print("wrote %s: %d vertices, %d triangles" % (path, len(verts), len(tris)))


def torus(major=1.0, minor=0.32, nu=72, nv=36):
    verts = []
    for i in range(nu):
        u = 2.0 * math.pi * i / nu
        for j in range(nv):
            v = 2.0 * math.pi * j / nv
            rho = major + minor * math.cos(v)
            verts.append((rho * math.cos(u), minor * math.sin(v), rho * math.sin(u)))
    idx = lambda i, j: (i % nu) * nv + (j % nv)
    tris = []
    for i in range(nu):
        for j in range(nv):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            tris += [(a, c, b), (a, d, c)]

    def outward(t):
        # From the tube's centre circle to the triangle's centroid.
        p = [sum(verts[k][m] for k in t) / 3.0 for m in range(3)]
        r = math.hypot(p[0], p[2])
        return (p[0] - major * p[0] / r, p[1], p[2] - major * p[2] / r)

    write_off("torus.off", "torus about y: major radius %g, tube radius %g, %d x %d (data/make_meshes.py)"
              % (major, minor, nu, nv), verts, tris, outward)


def platter(radius=1.0, height=0.08, n=128):
    verts = [(0.0, 0.0, 0.0), (0.0, height, 0.0)]  # cap centres
    for y in (0.0, height):
        for i in range(n):
            a = 2.0 * math.pi * i / n
            verts.append((radius * math.cos(a), y, radius * math.sin(a)))
    bottom = lambda i: 2 + i % n
    top = lambda i: 2 + n + i % n
    tris = []
    for i in range(n):
        tris.append((0, bottom(i), bottom(i + 1)))          # bottom cap, facing -y
        tris.append((1, top(i + 1), top(i)))                # top cap, facing +y
        tris.append((bottom(i), top(i), top(i + 1)))        # side, facing out
        tris.append((bottom(i), top(i + 1), bottom(i + 1)))

    def outward(t):
        if 0 in t:
            return (0.0, -1.0, 0.0)
        if 1 in t:
            return (0.0, 1.0, 0.0)
        p = [sum(verts[k][m] for k in t) / 3.0 for m in range(3)]
        return (p[0], 0.0, p[2])

    write_off("platter.off", "closed disk about y: radius %g, height %g, %d segments (data/make_meshes.py)"
              % (radius, height, n), verts, tris, outward)


if __name__ == "__main__":
    torus()
    platter()
