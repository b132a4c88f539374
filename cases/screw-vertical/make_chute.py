"""Writes chute.stl, the side inlet of cases/screw-vertical (and full.toml).

Seed 002 feeds 4 kg/s "declining" at 2 m/s through an inlet of 250 mm (its
table 1: the casing's own diameter) but does not draw it. Here the inlet is a
gravity chute on the +x side of the casing (radius R = 0.125 m) as wide as the
casing, open towards the casing window of the case's `openings` (z = Z0..,
half-angle asin(W / R) = 90°: the whole +x half of the casing):

- floor: a ruled surface from the window's bottom arc (z = Z0 on the
  casing) up and out to x = X_OUT at SLOPE_DEG, so that what lands in the
  chute slides into the bottom pitch by gravity. (A flat floor, the first
  version, held the cohesive coal still: the pile's face stopped at the
  casing radius, 6.5 mm outside the blade tips, and the screw ran empty.)
- two side walls at y = ±W from the casing to X_OUT, floor to Z_TOP;
- the outer wall at x = X_OUT, floor to Z_TOP. The top is open; above the
  window the casing itself closes the inner side.

The floor starts on the casing arc, not on a plane, so that no gap between
the casing and the floor lets a sphere (r = 6 mm) fall out of the chute.
The narrower chutes of the earlier runs (README.md): --half-width 0.06 --z0
0.06 --slope 50 --top 0.40 (a ±28.7° window) and --half-width 0.108253
(±60°).
Run: python3 cases/screw-vertical/make_chute.py (the case's chute); the
options change the shape (--help), for variants written elsewhere (--out).
"""
import argparse
import math
import os

R = 0.125  # casing radius, m
W = R  # chute half-width, m (window half-angle asin(W / R) = 90°)
Z0 = 0.04  # window bottom, m
X_OUT = 0.25  # outer wall, m
Z_TOP = 0.42  # chute top, m
SLOPE_DEG = 45.0  # floor inclination from the horizontal
N_ARC = 12  # floor strips across the chute


def x_casing(y):
    return math.sqrt(R * R - y * y)


def z_floor(x, y):
    return Z0 + math.tan(math.radians(SLOPE_DEG)) * (x - x_casing(y))


def quad(a, b, c, d):
    """Two triangles of the quad a b c d (in order around it)."""
    return [(a, b, c), (a, c, d)]


def triangles():
    ys = [-W + 2.0 * W * k / N_ARC for k in range(N_ARC + 1)]
    tris = []
    for y0, y1 in zip(ys, ys[1:]):
        # floor strip from the arc to the outer wall
        tris += quad((x_casing(y0), y0, Z0), (X_OUT, y0, z_floor(X_OUT, y0)),
                     (X_OUT, y1, z_floor(X_OUT, y1)), (x_casing(y1), y1, Z0))
        # outer wall strip from the floor to the top
        tris += quad((X_OUT, y0, z_floor(X_OUT, y0)), (X_OUT, y0, Z_TOP),
                     (X_OUT, y1, Z_TOP), (X_OUT, y1, z_floor(X_OUT, y1)))
    for y in (-W, W):
        xc = x_casing(y)
        # side wall: the polygon casing-bottom, outer-bottom, outer-top, casing-top
        tris += quad((xc, y, Z0), (X_OUT, y, z_floor(X_OUT, y)), (X_OUT, y, Z_TOP), (xc, y, Z_TOP))
    return tris


def normal(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    s = math.sqrt(sum(x * x for x in n))
    return [x / s for x in n]


def main():
    global W, Z0, SLOPE_DEG, Z_TOP
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--half-width", type=float, default=W, help="m (at most the casing radius)")
    ap.add_argument("--z0", type=float, default=Z0, help="window bottom, m")
    ap.add_argument("--slope", type=float, default=SLOPE_DEG, help="floor inclination, degrees")
    ap.add_argument("--top", type=float, default=Z_TOP, help="chute top, m")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "chute.stl"))
    a = ap.parse_args()
    if not 0.0 < a.half_width <= R:
        raise SystemExit(f"make_chute: --half-width {a.half_width}: must lie in (0, {R}] (the casing radius)")
    W, Z0, SLOPE_DEG, Z_TOP = a.half_width, a.z0, a.slope, a.top
    path = a.out
    lines = ["solid chute"]
    tris = triangles()
    for t in tris:
        n = normal(*t)
        lines.append(f"  facet normal {n[0]:.6g} {n[1]:.6g} {n[2]:.6g}")
        lines.append("    outer loop")
        lines += [f"      vertex {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}" for p in t]
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid chute")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {path}: {len(tris)} triangles, window half-angle "
          f"{math.degrees(math.asin(W / R)):.2f} deg, floor at {SLOPE_DEG} deg")


if __name__ == "__main__":
    main()
