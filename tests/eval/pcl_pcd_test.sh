#!/usr/bin/env bash
# The capture's PCD files read by PCL's own reader (pcl_pcd2ply, Debian's pcl-tools):
# cloud.pcd gives exactly the points of cloud.ply, cloud_organized.pcd is WIDTH x HEIGHT of
# the image with NaN where there is no return and its valid points in the same order, and
# both carry the identity viewpoint (the points are already in the world frame), so a tool
# that applies the sensor pose does not move them. Exit 77 (skipped) when pcl_pcd2ply is
# missing outside CI; in CI ($CI set) that is a failure. $1 = binpick, $2 = source dir.
src="$2"
source "$src/tests/support/cli_test_lib.sh" "$@"
if ! command -v pcl_pcd2ply >/dev/null; then
  [ -n "${CI:-}" ] && fail "pcl_pcd2ply missing in CI (scripts/setup.sh installs pcl-tools)"
  echo "SKIP: pcl_pcd2ply not installed (apt-get install pcl-tools)"
  exit 77
fi
"$binpick" capture --scenario "$src/tests/data/trials_tiny.json" --seed 11 --out "$tmp/cap" \
  >/dev/null 2>"$tmp/err" || fail "capture: $(cat "$tmp/err")"
for f in cloud cloud_organized; do
  pcl_pcd2ply -format 0 "$tmp/cap/$f.pcd" "$tmp/$f.pcl.ply" >"$tmp/pcl.out" 2>&1 ||
    fail "pcl_pcd2ply $f.pcd: $(cat "$tmp/pcl.out")"
done
/usr/bin/python3 - "$tmp" <<'PY' || fail "PCL's reading of the PCD files differs"
import json, math, struct, sys
d = sys.argv[1]
cam = json.load(open(d + "/cap/camera.json"))
def ours(path):  # our binary little-endian PLY: the reference points
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    n = int([l for l in data[:end].decode().splitlines() if l.startswith("element vertex")][0].split()[2])
    return [struct.unpack_from("<3f", data, end + 12 * i) for i in range(n)]
def pcl(path):  # PCL's ASCII PLY: vertices, then its camera element
    lines = open(path).read().splitlines()
    end = lines.index("end_header")
    n = int([l for l in lines[:end] if l.startswith("element vertex")][0].split()[2])
    verts = [tuple(float(x) for x in l.split()) for l in lines[end + 1:end + 1 + n]]
    camera = [float(x) for x in lines[end + 1 + n].split()]
    return verts, camera
ref = ours(d + "/cap/cloud.ply")
assert len(ref) == cam["returns"] > 1000, (len(ref), cam["returns"])
close = lambda a, b: all(abs(x - y) <= 1e-6 * max(1.0, abs(y)) for x, y in zip(a, b))
flat, flat_cam = pcl(d + "/cloud.pcl.ply")
assert len(flat) == len(ref), (len(flat), len(ref))
bad = [i for i in range(len(ref)) if not close(flat[i], ref[i])]
assert not bad, ("cloud.pcd point", bad[0], flat[bad[0]], ref[bad[0]])
org, org_cam = pcl(d + "/cloud_organized.pcl.ply")
w, h = cam["width"], cam["height"]
assert len(org) == w * h, (len(org), w, h)
# PCL's camera element: viewpoint (3), axes (9), ..., viewport = the organised size.
assert org_cam[0:3] == [0, 0, 0] and org_cam[3:12] == [1, 0, 0, 0, 1, 0, 0, 0, 1], org_cam[:12]
assert flat_cam[0:3] == [0, 0, 0], flat_cam[:3]
assert [int(org_cam[17]), int(org_cam[18])] == [w, h], org_cam[17:19]
valid = [p for p in org if not any(math.isnan(x) for x in p)]
nan = len(org) - len(valid)
assert nan == w * h - cam["returns"] and nan > 0, (nan, w * h, cam["returns"])
assert len(valid) == len(ref) and close(valid[0], ref[0]) and close(valid[-1], ref[-1]), \
    (valid[0], ref[0])
bad = [i for i in range(len(ref)) if not close(valid[i], ref[i])]
assert not bad, ("organised point", bad[0])
PY
echo "pcl_pcd_test: ok"
