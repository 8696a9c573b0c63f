#!/bin/bash
# End-to-end: `binpick render --replay` writes OUT/replay.html (self-contained: three.js
# inlined, the recording's JSON inside) and names it in its output; without --replay there
# is none; `trials --replay` without --snapshots is one error line, exit 2. (Seed 1: a
# trial that executes a grasp; seed 3 finds none under the paper's finger rule.)
# $1 = binpick executable, $2 = source dir.
# binpick, tmp, fail, expect and json_get:
source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"
SRC=$2
SC="$SRC/tests/data/trials_tiny.json"

"$binpick" render --scenario "$SC" --seed 1 --index 0 --out "$tmp/r" --width 64 --height 48 \
  --replay > "$tmp/out.json" || fail "render --replay"
H="$tmp/r/replay.html"
[ -s "$H" ] || fail "no replay.html"
/usr/bin/python3 - "$tmp/out.json" "$H" <<'PY' || fail "replay content"
import base64, json, re, struct, sys
out = json.load(open(sys.argv[1]))
html = open(sys.argv[2]).read()
assert out["replay"].endswith("/replay.html"), out
assert out["replay_bytes"] == len(html.encode()), (out["replay_bytes"], len(html.encode()))
assert not re.search(r'<script[^>]+src=', html), "external script"
m = re.search(r'<script type="application/json" id="replay-data">(.*?)</script>', html, re.S)
data = json.loads(m.group(1))
assert data["format"] == "binpick-replay/1"
n = len(data["scene"]["bodies"])
pile = data["pile"]
poses = base64.b64decode(pile["poses"])
assert len(poses) == 4 * 7 * n * pile["frames"], "pose array size"
q = struct.unpack_from("<7f", poses, 0)
assert abs(sum(x * x for x in q[3:]) - 1.0) < 1e-3, "unit quaternion"
pick = data["picks"][0]
phases = [p[0] for p in pick["track"]["phases"]]
assert data["pile"]["phases"][0][0] == "settle"
assert phases[:2] == ["approach", "close"], phases
print("frames", pile["frames"], pick["track"]["frames"], "bytes", out["replay_bytes"])
PY
grep -q 'replay.html' "$tmp/r/snapshot.json" || fail "replay.html not listed in snapshot.json"

"$binpick" render --scenario "$SC" --seed 3 --index 0 --out "$tmp/plain" --width 64 --height 48 \
  > "$tmp/plain.json" || fail "render"
[ -e "$tmp/plain/replay.html" ] && fail "replay.html without --replay"
grep -q '"replay' "$tmp/plain.json" && fail "replay named without --replay"

"$binpick" trials --scenario "$SC" --trials 1 --replay --out "$tmp/t" > /dev/null 2> "$tmp/err"
[ $? -eq 2 ] || fail "trials --replay without --snapshots: exit code"
[ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "more than one error line: $(cat "$tmp/err")"
grep -q '^binpick: error: --replay' "$tmp/err" || fail "error line: $(cat "$tmp/err")"
echo "replay cli: ok"
