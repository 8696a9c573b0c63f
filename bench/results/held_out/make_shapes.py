#!/usr/bin/env python3
"""Writes the held-out workpieces: shapes binpick's method was not developed on.

Usage: python3 bench/results/held_out/make_shapes.py [OUT_DIR]   (default: beside it)

They reuse models/generate_models.py's convex prisms. held_out_a.json mixes five solid
and sheet shapes in a 60 x 60 cm bin under the paper's 4 m head; held_out_b.json five
others (two of them 3 mm thick, far under dz = 2 cm) in the 50 x 50 cm bin of
small_bin.json. See notes.md.
"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "models"))
from generate_models import bent_sheet, box, cylinder, prism, ring_sectors, write_obj  # noqa: E402


def star():
    # Five-point star plate, 130 mm tip to tip, 8 mm thick: a pentagon and five triangles.
    R, r, t = 0.065, 0.027, 0.008
    core = [(r * math.cos(math.pi / 2 + 2 * math.pi * k / 5 + math.pi / 5),
             r * math.sin(math.pi / 2 + 2 * math.pi * k / 5 + math.pi / 5)) for k in range(5)]
    pieces = [prism(core, 0, t)]
    for k in range(5):
        a = math.pi / 2 + 2 * math.pi * k / 5
        tip = (R * math.cos(a), R * math.sin(a))
        p0, p1 = core[(k - 1) % 5], core[k]
        ccw = (p1[0] - p0[0]) * (tip[1] - p0[1]) - (p1[1] - p0[1]) * (tip[0] - p0[0]) > 0
        pieces.append(prism([p0, p1, tip] if ccw else [p1, p0, tip], 0, t))
    return pieces


def bolt():
    # M16 x 90 hex bolt: a head 24 mm across flats and 10 mm high.
    head = [(0.0139 * math.cos(k * math.pi / 3), 0.0139 * math.sin(k * math.pi / 3))
            for k in range(6)]
    return [prism(head, 0, 0.010), cylinder(0.008, 0.010, 0.100, 16)]


def block():
    return [box(-0.045, 0.045, -0.03, 0.03, 0, 0.025)]  # 90 x 60 x 25 mm


def z_bracket():
    # 6 mm sheet, 50 mm wide: a 60 mm top flange, a 50 mm web, a 70 mm bottom flange.
    c = [(0.06, 0.053), (0.0, 0.053), (0.0, 0.003), (-0.07, 0.003)]
    return bent_sheet(c, 0.006, -0.025, 0.025)


def triangle():
    return [prism([(0, 0), (0.11, 0), (0, 0.08)], 0, 0.012)]  # 110 x 80 mm, 12 mm thick


def thin_plate():
    return [box(-0.05, 0.05, -0.03, 0.03, 0, 0.003)]  # 100 x 60 x 3 mm


def thin_washer():
    return ring_sectors(0, 0, 0.012, 0.03, 0, 0.003, 12)  # Ø60 / Ø24 x 3 mm


def long_rod():
    return [cylinder(0.006, 0, 0.2, 12)]  # Ø12 x 200 mm


def big_ring():
    return ring_sectors(0, 0, 0.05, 0.07, 0, 0.015, 16)  # Ø140 / Ø100 x 15 mm


def hat():
    # Hat section of 4 mm sheet, 60 mm long: a 70 x 40 mm crown and two 35 mm brims.
    c = [(0.07, 0.002), (0.035, 0.002), (0.035, 0.04), (-0.035, 0.04), (-0.035, 0.002),
         (-0.07, 0.002)]
    return bent_sheet(c, 0.004, -0.03, 0.03)


SHAPES = {"star": star, "bolt": bolt, "block": block, "z_bracket": z_bracket,
          "triangle": triangle, "thin_plate": thin_plate, "thin_washer": thin_washer,
          "long_rod": long_rod, "big_ring": big_ring, "hat": hat}

if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else HERE
    for name, make in SHAPES.items():
        write_obj(os.path.join(out, name + ".obj"), name, make())
