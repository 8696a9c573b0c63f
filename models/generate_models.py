#!/usr/bin/env python3
"""Writes the built-in workpieces of binpick as OBJ files, one object per convex piece.

Usage: python3 models/generate_models.py [OUT_DIR]   (default: the folder of this script)

Every piece is a convex prism: a convex polygon extruded along one axis. Non-convex parts
(brackets, channels, parts with holes) are several pieces that touch but do not overlap
(except where noted), because MuJoCo collides the convex hull of each mesh geom and
computes mass from the sum of the pieces. Units: metres. Part frame: the origin at the
part's natural datum (a corner or the axis of a bore), z is the extrusion/thickness axis.
The output is deterministic (fixed formatting, no timestamps).
"""
import math
import os
import sys

# Axis mappings (u, v, w) -> (x, y, z); each is right-handed so extruded faces face out.
AXES = {"z": (0, 1, 2), "x": (1, 2, 0), "y": (2, 0, 1)}


def prism(poly, w0, w1, axis="z"):
    """Convex CCW polygon [(u, v)] extruded from w0 to w1 along `axis`: (verts, faces)."""
    iu, iv, iw = AXES[axis]
    verts = []
    for w in (w0, w1):
        for u, v in poly:
            p = [0.0, 0.0, 0.0]
            p[iu], p[iv], p[iw] = u, v, w
            verts.append(tuple(p))
    n = len(poly)
    faces = []
    for i in range(1, n - 1):  # bottom (reversed) and top fans
        faces.append((0, i + 1, i))
        faces.append((n, n + i, n + i + 1))
    for i in range(n):  # sides
        j = (i + 1) % n
        faces.append((i, j, n + j))
        faces.append((i, n + j, n + i))
    return verts, faces


def box(x0, x1, y0, y1, z0, z1):
    return prism([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], z0, z1, "z")


def ring_sectors(cx, cy, r_in, r_out, z0, z1, sectors, arc_points=3, start=0.0):
    """An annulus as `sectors` convex pieces: outer arc with `arc_points` vertices, the
    bore side one chord per sector (the bore is a regular `sectors`-gon)."""
    pieces = []
    for s in range(sectors):
        a0 = start + 2 * math.pi * s / sectors
        a1 = start + 2 * math.pi * (s + 1) / sectors
        poly = [(cx + r_in * math.cos(a0), cy + r_in * math.sin(a0))]
        for k in range(arc_points):
            a = a0 + (a1 - a0) * k / (arc_points - 1)
            poly.append((cx + r_out * math.cos(a), cy + r_out * math.sin(a)))
        poly.append((cx + r_in * math.cos(a1), cy + r_in * math.sin(a1)))
        pieces.append(prism(poly, z0, z1))
    return pieces


def cylinder(r, z0, z1, sides, axis="z"):
    poly = [(r * math.cos(2 * math.pi * k / sides), r * math.sin(2 * math.pi * k / sides))
            for k in range(sides)]
    return prism(poly, z0, z1, axis)


def l_bracket():
    # 120 x 60 base and 80 mm leg, 8 mm plate.
    t = 0.008
    return [box(0, 0.12, -0.03, 0.03, 0, t), box(0, t, -0.03, 0.03, t, 0.08)]


def t_bar():
    # 180 mm long T section: 60 x 8 mm flange on a 8 x 40 mm stem.
    return [box(-0.09, 0.09, -0.004, 0.004, 0, 0.04),
            box(-0.09, 0.09, -0.03, 0.03, 0.04, 0.048)]


def u_channel():
    # 160 mm long, 60 mm wide, 40 mm high, 6 mm walls.
    t = 0.006
    return [box(-0.08, 0.08, -0.03, 0.03, 0, t),
            box(-0.08, 0.08, -0.03, -0.03 + t, t, 0.04),
            box(-0.08, 0.08, 0.03 - t, 0.03, t, 0.04)]


def flange():
    # Ø120 mm plate, 12 mm thick, Ø40 mm bore.
    return ring_sectors(0, 0, 0.02, 0.06, 0, 0.012, 12)


def hex_nut():
    # 60 mm across flats, 30 mm thick, Ø36 mm bore: 12 quadrilateral prisms, each from
    # a hexagon corner to the middle of a flat.
    af2 = 0.03
    corner = af2 / math.cos(math.pi / 6)
    r_in = 0.018
    pieces = []
    for s in range(12):
        a0 = math.pi / 6 * s
        a1 = math.pi / 6 * (s + 1)
        r0 = corner if s % 2 == 0 else af2
        r1 = af2 if s % 2 == 0 else corner
        poly = [(r_in * math.cos(a0), r_in * math.sin(a0)),
                (r0 * math.cos(a0), r0 * math.sin(a0)),
                (r1 * math.cos(a1), r1 * math.sin(a1)),
                (r_in * math.cos(a1), r_in * math.sin(a1))]
        pieces.append(prism(poly, 0, 0.03))
    return pieces


def connecting_rod():
    # 200 mm overall: big end Ø80/Ø48 at x = 0, small end Ø44/Ø22 at x = 0.138, tapered
    # beam between (it overlaps the ends' outer arcs by under 1 cm^3).
    t = 0.018
    pieces = ring_sectors(0, 0, 0.024, 0.04, 0, t, 8, start=math.pi / 8)
    pieces += ring_sectors(0.138, 0, 0.011, 0.022, 0, t, 6, start=math.pi / 6)
    beam = [(0.036, -0.014), (0.119, -0.008), (0.119, 0.008), (0.036, 0.014)]
    pieces.append(prism(beam, 0.003, t - 0.003))
    return pieces


def gear_blank():
    # Ø100 mm disc, 16 mm thick, with a Ø50 mm hub standing 12 mm proud, Ø24 mm bore.
    pieces = ring_sectors(0, 0, 0.012, 0.05, 0, 0.016, 8)
    pieces += ring_sectors(0, 0, 0.012, 0.025, 0.016, 0.028, 8, arc_points=2)
    return pieces


def angle_plate():
    # 150 mm long, 100 x 100 mm faces, 12 mm plate, two 10 mm gussets.
    t = 0.012
    gusset = [(t, t), (0.08, t), (t, 0.08)]
    return [box(0, 0.15, 0, 0.1, 0, t), box(0, 0.15, 0, t, t, 0.1),
            prism(gusset, 0.0, 0.01, "x"), prism(gusset, 0.14, 0.15, "x")]


def dowel_pin():
    # Ø16 x 80 mm.
    return [cylinder(0.008, 0, 0.08, 16)]


def clevis_pin():
    # Ø20 x 100 mm shank with a Ø32 x 6 mm head.
    return [cylinder(0.01, 0, 0.1, 16), cylinder(0.016, 0.1, 0.106, 16)]


def cross_bracket():
    # 150 x 150 mm plus-shaped plate, 40 mm wide arms, 10 mm thick: a bar along x and
    # the two arms along y butting against its sides.
    t = 0.010
    return [box(-0.075, 0.075, -0.02, 0.02, 0, t),
            box(-0.02, 0.02, 0.02, 0.075, 0, t),
            box(-0.02, 0.02, -0.075, -0.02, 0, t)]


def washer():
    # Ø70 mm spacer ring, 10 mm thick, Ø30 mm bore.
    return ring_sectors(0, 0, 0.015, 0.035, 0, 0.010, 12)


def bent_sheet(centreline, t, y0, y1):
    """A sheet of thickness t along a polyline [(x, z)] in the x-z plane, extruded over
    y0..y1: one convex quadrilateral per segment, the segments mitred on the bisector of
    each bend so that neighbours share their joint face (no gap, no overlap)."""
    n = len(centreline)
    dirs, normals = [], []
    for i in range(n - 1):
        dx = centreline[i + 1][0] - centreline[i][0]
        dz = centreline[i + 1][1] - centreline[i][1]
        length = math.hypot(dx, dz)
        dirs.append((dx / length, dz / length))
        normals.append((-dz / length, dx / length))  # left of the direction of travel

    def offset_point(i, side):
        # The sheet's face at vertex i on `side` (+1 left, -1 right): the end of a segment
        # at the ends, the intersection of the two faces' lines (the mitre) at a bend.
        x, z = centreline[i]
        if i == 0 or i == n - 1:
            nx, nz = normals[0 if i == 0 else n - 2]
            return (x + side * 0.5 * t * nx, z + side * 0.5 * t * nz)
        mx, mz = normals[i - 1][0] + normals[i][0], normals[i - 1][1] + normals[i][1]
        scale = 0.5 * t / (mx * normals[i][0] + mz * normals[i][1])  # (scale m).n = t/2
        return (x + side * scale * mx, z + side * scale * mz)

    pieces = []
    for i in range(n - 1):
        quad = [offset_point(i, -1), offset_point(i + 1, -1),
                offset_point(i + 1, 1), offset_point(i, 1)]  # CCW in (x, z)
        # The "y" axis maps (u, v) to (z, x): swap, and reverse to stay counter-clockwise.
        pieces.append(prism([(z, x) for x, z in reversed(quad)], y0, y1, "y"))
    return pieces


def bent_bracket():
    # 6 mm steel sheet, 60 mm wide: a 100 mm base and an 80 mm leg bent up by 45 degrees
    # (a 135 degree bend), mitred at the bend.
    a = math.radians(45)
    t = 0.006
    centreline = [(0.1, 0.5 * t), (0.0, 0.5 * t),
                  (-0.08 * math.cos(a), 0.5 * t + 0.08 * math.sin(a))]
    return bent_sheet(centreline, t, -0.03, 0.03)


MODELS = {
    "l_bracket": l_bracket, "t_bar": t_bar, "u_channel": u_channel, "flange": flange,
    "hex_nut": hex_nut, "connecting_rod": connecting_rod, "gear_blank": gear_blank,
    "angle_plate": angle_plate, "dowel_pin": dowel_pin, "clevis_pin": clevis_pin,
    "cross_bracket": cross_bracket, "washer": washer, "bent_bracket": bent_bracket,
}


def write_obj(path, name, pieces):
    lines = ["# binpick workpiece '%s': one object per convex piece, metres" % name]
    base = 1
    for k, (verts, faces) in enumerate(pieces):
        lines.append("o %s_%d" % (name, k))
        lines += ["v %.6f %.6f %.6f" % v for v in verts]
        lines += ["f %d %d %d" % (a + base, b + base, c + base) for a, b, c in faces]
        base += len(verts)
    with open(path, "w", encoding="ascii", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    for name, make in MODELS.items():
        write_obj(os.path.join(out, name + ".obj"), name, make())


if __name__ == "__main__":
    main()
