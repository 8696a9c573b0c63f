#!/usr/bin/env bash
# binpick capture: a depth frame of a settled pile as depth.png, camera.json, cloud.ply and
# cloud.pcd; the same command gives the same bytes; bad options and scenarios are one
# error line, exit status 2, and no files.
set -euo pipefail
binpick="$1"
src="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
tiny="$src/tests/data/trials_tiny.json"

out=$("$binpick" capture --scenario "$tiny" --seed 11 --index 0 --out "$tmp/a")
for f in depth.png camera.json cloud.ply cloud.pcd; do
  [ -s "$tmp/a/$f" ] || fail "missing $f"
done
if ls "$tmp/a" | grep -q partial; then fail "a partial file is left"; fi
grep -q '"points":307200' <<< "$out" || fail "points: $out"
grep -q '"pile_status":"settled"' <<< "$out" || fail "pile_status: $out"
[ "$(head -c 4 "$tmp/a/depth.png" | tail -c 3)" = "PNG" ] || fail "depth.png is not a PNG"
grep -aq '^DATA binary$' "$tmp/a/cloud.pcd" || fail "cloud.pcd header"
grep -aq '^format binary_little_endian 1.0$' "$tmp/a/cloud.ply" || fail "cloud.ply header"
grep -q '"depth_unit_m": 0.0001' "$tmp/a/camera.json" || fail "camera.json depth_unit_m"
grep -q '"fx": 1000.0' "$tmp/a/camera.json" || fail "camera.json fx"

# Deterministic: the same pile and camera stream give the same bytes; another trial not.
"$binpick" capture --scenario "$tiny" --seed 11 --index 0 --out "$tmp/b" > /dev/null
for f in depth.png cloud.ply cloud.pcd camera.json; do
  cmp -s "$tmp/a/$f" "$tmp/b/$f" || fail "$f differs between two identical runs"
done
"$binpick" capture --scenario "$tiny" --seed 11 --index 1 --out "$tmp/c" > /dev/null
if cmp -s "$tmp/a/depth.png" "$tmp/c/depth.png"; then fail "trial 1's frame equals trial 0's"; fi

# Errors: exit 2, one line, nothing written.
expect_error() {
  local what="$1" pattern="$2"
  shift 2
  set +e
  "$@" > "$tmp/stdout" 2> "$tmp/stderr"
  local status=$?
  set -e
  [ "$status" -eq 2 ] || fail "$what: exit status $status, expected 2"
  grep -q "$pattern" "$tmp/stderr" || fail "$what: stderr '$(cat "$tmp/stderr")' lacks '$pattern'"
  [ ! -e "$tmp/none" ] || fail "$what: output written"
}
expect_error "negative index" "index" "$binpick" capture --scenario "$tiny" --index -1 --out "$tmp/none"
printf '{"depth_camera": {"width": 0}}' > "$tmp/bad_width.json"
expect_error "bad width" "depth_camera.width" "$binpick" capture --scenario "$tmp/bad_width.json" --out "$tmp/none"
printf '{"depth_camera": {"noise": {"gamma": 3}}}' > "$tmp/bad_key.json"
expect_error "unknown key" "gamma" "$binpick" capture --scenario "$tmp/bad_key.json" --out "$tmp/none"
set +e
"$binpick" capture --scenario "$tiny" > /dev/null 2>&1
status=$?
set -e
[ "$status" -ne 0 ] || fail "--out is required"
echo "capture CLI test passed"
