#!/usr/bin/env python3
"""A complete small external planner for binpick (standard library only).

binpick runs it once per pick as `--planner exec:"python3 examples/planners/top_surface.py"`,
writes the request (JSON) on its standard input and reads the reply (JSON) from its
standard output. It grasps the highest surface in the bin: the returns within 1 cm of the
highest point and 5 cm of it around, their principal axes in the horizontal plane, a grasp
across the narrow axis (and one across the long axis as the second choice).
"""
import json
import math
import struct
import sys


def read_ply(path):
    """The points of a binpick cloud.ply: binary little-endian float x, y, z (world)."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    count = next(int(line.split()[2]) for line in header if line.startswith("element vertex"))
    return list(struct.iter_unpack("<3f", data[end:end + 12 * count]))


def main():
    request = json.load(sys.stdin)
    gripper, bin_ = request["gripper"], request["bin"]
    half_x, half_y = bin_["inner_size"][0] / 2, bin_["inner_size"][1] / 2
    points = [p for p in read_ply(request["files"]["ply"])
              if abs(p[0]) < half_x - 0.01 and abs(p[1]) < half_y - 0.01
              and p[2] > bin_["floor_z"] + 0.003]
    if not points:
        json.dump({"grasps": []}, sys.stdout)  # an empty bin: no grasp
        return
    top = max(points, key=lambda p: p[2])
    patch = [p for p in points
             if p[2] > top[2] - 0.01 and math.hypot(p[0] - top[0], p[1] - top[1]) < 0.05]
    mx = sum(p[0] for p in patch) / len(patch)
    my = sum(p[1] for p in patch) / len(patch)
    sxx = sum((p[0] - mx) ** 2 for p in patch)
    syy = sum((p[1] - my) ** 2 for p in patch)
    sxy = sum((p[0] - mx) * (p[1] - my) for p in patch)
    major = 0.5 * math.atan2(2 * sxy, sxx - syy)  # angle of the long axis
    grasps = []
    for closing_angle, score in ((major + math.pi / 2, 1.0), (major, 0.5)):
        c, s = math.cos(closing_angle), math.sin(closing_angle)
        along = [(p[0] - mx) * c + (p[1] - my) * s for p in patch]
        lo, hi = min(along), max(along)
        width = hi - lo
        if width + 2 * gripper["min_opening_clearance"] > gripper["max_opening"]:
            continue
        mid = 0.5 * (lo + hi)
        grasps.append({
            "position": [mx + mid * c, my + mid * s, top[2] - gripper["insertion_depth"]],
            "approach": [0.0, 0.0, -1.0],
            "closing": [c, s, 0.0],
            "opening": width,
            "score": score,
        })
    json.dump({"grasps": grasps}, sys.stdout)


if __name__ == "__main__":
    main()
