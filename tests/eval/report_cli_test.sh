#!/bin/bash
# End-to-end: `binpick trials` on a tiny scenario, then `binpick report DIR`: the page
# exists, is self-contained (no script, no remote resource) and references only files
# that exist; with snapshots of the run, the failures' pictures are linked. Bad folders
# exit 2 with one error line.
# $1 = binpick executable, $2 = source dir.
set -u
BIN=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
SC="$SRC/tests/data/trials_tiny.json"

"$BIN" trials --scenario "$SC" --trials 2 --seed 3 --threads 1 --criteria paper,centroid \
  --out "$TMP/run" > /dev/null 2>&1 || fail "trials"
"$BIN" report "$TMP/run" > "$TMP/out" || fail "report"
[ "$(cat "$TMP/out")" = "$TMP/run/report.html" ] || fail "printed path: $(cat "$TMP/out")"
H="$TMP/run/report.html"
[ -s "$H" ] || fail "no report.html"
grep -q '<svg' "$H" || fail "no SVG figure"
grep -q 'id="comparisons"' "$H" || fail "no comparisons section"
grep -qi '<script' "$H" && fail "script in the report"
grep -Eq '(src|href)="(https?:)?//' "$H" && fail "remote reference"
python3 - "$TMP/run" <<'PY' || fail "a referenced file is missing"
import os, re, sys
d = sys.argv[1]
html = open(os.path.join(d, "report.html")).read()
refs = [v for _, v in re.findall(r'(src|href)="([^"]*)"', html)
        if v and not v.startswith("#") and not v.startswith("data:")]
missing = [r for r in refs if not os.path.isfile(os.path.join(d, r))]
if missing:
    sys.exit("missing: %s" % missing)
PY

# Snapshots rendered into the folder (as --snapshots does) are linked.
"$BIN" render --scenario "$SC" --seed 3 --index 1 --criterion paper,centroid \
  --out "$TMP/run/snapshots/trial_000001" --width 96 --height 72 > /dev/null || fail "render"
"$BIN" report "$TMP/run" > /dev/null || fail "report with snapshots"
grep -q 'snapshots/trial_000001/top.png' "$H" || fail "snapshot not linked"
"$BIN" report "$TMP/run" --embed-images > /dev/null || fail "report --embed-images"
grep -q 'data:image/png;base64,' "$H" || fail "no embedded image"
grep -q 'src="snapshots/' "$H" && fail "file reference left with --embed-images"

# Not a run folder: exit 2, one line.
mkdir -p "$TMP/empty"
"$BIN" report "$TMP/empty" > /dev/null 2> "$TMP/err"
[ $? -eq 2 ] || fail "empty folder: exit status"
[ "$(wc -l < "$TMP/err")" -eq 1 ] || fail "empty folder: $(cat "$TMP/err")"
[ ! -e "$TMP/empty/report.html" ] || fail "report written for an empty folder"
echo "report CLI: ok"
