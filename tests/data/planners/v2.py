#!/usr/bin/env python3
# A protocol-2 planner, standard library only: checks the v2 request (organised cloud,
# grazing limit), finds the highest return inside the bin in cloud_organized.pcd and
# replies with grasps on it. argv[1] picks the reply:
#   ranked    a grasp meant to fail (fingers opened 1 cm, landing on the part), then
#             grasps across the top point along x and y (for --planner-attempts);
#   openings  one grasp per pre_grasp_opening case (default, valid, too wide, too narrow);
#   bad_info  an info object over 4 KiB;  not_object  info that is a list.
# Writes a line to stderr (for --planner-log) and burns some CPU time (for the CPU clock).
import json, math, struct, sys

mode = sys.argv[1] if len(sys.argv) > 1 else "ranked"
request = json.load(sys.stdin)
assert request["protocol"] == "binpick-planner/2", request["protocol"]
assert "binpick-planner/1" in request["reply_protocols"], request["reply_protocols"]
assert request["camera"]["max_incidence_rad"] > 0, request["camera"]
cam = json.load(open(request["files"]["camera_json"]))
assert cam["max_incidence_rad"] == request["camera"]["max_incidence_rad"], cam
data = open(request["files"]["pcd_organized"], "rb").read()
end = data.index(b"DATA binary\n") + len(b"DATA binary\n")
header = dict(l.split(" ", 1) for l in data[:end].decode().splitlines() if not l.startswith("#"))
w, h = int(header["WIDTH"]), int(header["HEIGHT"])
assert (w, h) == (cam["width"], cam["height"]), (w, h)
assert header["VIEWPOINT"] == "0 0 0 1 0 0 0", header["VIEWPOINT"]
half = [0.5 * s - 0.01 for s in request["bin"]["inner_size"]]
top = None
for i in range(w * h):
    x, y, z = struct.unpack_from("<3f", data, end + 12 * i)
    if math.isnan(z) or abs(x) > half[0] or abs(y) > half[1] or z < 0.004:
        continue
    if top is None or z > top[2]:
        top = (x, y, z)
busy = sum(i * i for i in range(300000))  # some CPU time
print("v2 planner: top point %s, busy %d" % (top, busy % 7), file=sys.stderr)
g = request["gripper"]
if top is None:
    print(json.dumps({"grasps": []}))
    sys.exit(0)
pos = [top[0], top[1], top[2] - g["insertion_depth"]]
def grasp(closing, opening, score, **extra):
    d = {"position": pos, "approach": [0, 0, -1], "closing": closing, "opening": opening,
         "score": score}
    d.update(extra)
    return d
info = {"wrapper": "v2.py", "mode": mode, "top": [round(c, 4) for c in top]}
if mode == "ranked":
    grasps = [grasp([1, 0, 0], 0.002, 1.0, pre_grasp_opening=0.01),
              grasp([1, 0, 0], 0.05, 0.8, pre_grasp_opening=0.1),
              grasp([0, 1, 0], 0.05, 0.7, pre_grasp_opening=0.1),
              grasp([0.7071, 0.7071, 0], 0.05, 0.6)]
elif mode == "openings":
    m = g["max_opening"]
    grasps = [grasp([1, 0, 0], 0.05, 0.9),
              grasp([1, 0, 0], 0.05, 0.8, pre_grasp_opening=0.09),
              grasp([1, 0, 0], 0.05, 0.7, pre_grasp_opening=m + 0.01),
              grasp([1, 0, 0], 0.05, 0.6, pre_grasp_opening=0.055)]
else:
    grasps = [grasp([1, 0, 0], 0.05, 0.9)]
if mode == "bad_info":
    info["padding"] = "x" * 5000
if mode == "not_object":
    info = [1, 2]
print(json.dumps({"protocol": "binpick-planner/2", "grasps": grasps, "info": info}))
