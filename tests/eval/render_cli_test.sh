#!/bin/bash
# End-to-end: `binpick render` replays trial I of a run and writes its views as PNG files
# (the outcome is the one `binpick pick` / `binpick trials` get for the same trial), the
# same bytes twice, and bad options exit 2 with one error line and no output.
# $1 = binpick executable, $2 = source dir.
# binpick, tmp, fail, expect and json_get:
source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"
SRC=$2
SC="$SRC/tests/data/trials_tiny.json"
is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; }

# 1. Trial 0 of seed 1 at a small size: every view it reached, and the outcome of pick.
"$binpick" render --scenario "$SC" --seed 1 --out "$tmp/r1" --width 160 --height 120 \
  > "$tmp/r1.json" || fail "render"
"$binpick" pick --scenario "$SC" --seed 1 > "$tmp/pick.json" || fail "pick"
outcome=$(json_get "$tmp/pick.json" "j['outcome']")
[ "$(json_get "$tmp/r1.json" "j['outcomes']['paper']")" = "$outcome" ] || fail "outcome differs from pick ($outcome)"
for f in pile top grasps_paper; do
  is_png "$tmp/r1/$f.png" || fail "$f.png missing or not a PNG"
done
if [ "$outcome" = success ]; then
  for f in closed_paper lifted_paper placed_paper; do is_png "$tmp/r1/$f.png" || fail "$f.png"; done
fi
[ "$(json_get "$tmp/r1/snapshot.json" "j['index'] == 0 and j['seed'] == 1 and j['outcomes']['paper']")" = "$outcome" ] || fail "snapshot.json"
[ "$(json_get "$tmp/r1.json" "sorted(j['files'] + ['snapshot.json']) == sorted(__import__('os').listdir('$tmp/r1'))")" = True ] || fail "files listed"
# PNG size is the one asked for (IHDR width and height, big-endian at bytes 16-23).
[ "$(od -An -tu1 -j16 -N8 "$tmp/r1/top.png" | tr -s ' ' | sed 's/^ //')" = "0 0 0 160 0 0 0 120" ] || fail "PNG size"

# 2. The same trial again (a camera given explicitly for the top view): same pile view.
"$binpick" render --scenario "$SC" --seed 1 --out "$tmp/r2" --width 160 --height 120 \
  --top-camera 0,0,2,0,0,0,20 > /dev/null || fail "render again"
cmp -s "$tmp/r1/pile.png" "$tmp/r2/pile.png" || fail "pile.png differs between runs"
cmp -s "$tmp/r1/grasps_paper.png" "$tmp/r2/grasps_paper.png" || fail "grasps differ between runs"
cmp -s "$tmp/r1/top.png" "$tmp/r2/top.png" && fail "--top-camera had no effect"

# 3. Bad options: exit 2, one line, nothing written.
bad() {
  local name=$1; shift
  "$binpick" render --scenario "$SC" --out "$tmp/bad_$name" "$@" \
    > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit $rc"
  [ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "$name: stderr: $(cat "$tmp/err")"
  [ ! -e "$tmp/bad_$name" ] || fail "$name: output folder created"
}
bad width --width 0
bad criterion --criterion no_such_criterion
bad camera --top-camera 1,2,3
bad camera_nan --oblique-camera 0,0,1,0,0,nan
bad fovy --table-camera 0,-1,1,0,0,0,200
bad index --index -1
"$binpick" render --scenario "$SC" > /dev/null 2>&1 && fail "no --out accepted"
echo "render CLI: ok"
