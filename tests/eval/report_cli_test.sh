#!/bin/bash
# End-to-end: `binpick trials` on a tiny scenario, then `binpick report DIR`: the page
# exists, is self-contained (no script, no remote resource) and references only files
# that exist; with snapshots of the run, the failures' pictures are linked. Bad folders
# exit 2 with one error line.
# $1 = binpick executable, $2 = source dir.
# binpick, tmp, fail, expect and json_get:
source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"
SRC=$2
SC="$SRC/tests/data/trials_tiny.json"

"$binpick" trials --scenario "$SC" --trials 2 --seed 3 --threads 1 --criteria paper,centroid \
  --out "$tmp/run" > /dev/null 2>&1 || fail "trials"
"$binpick" report "$tmp/run" > "$tmp/out" || fail "report"
[ "$(cat "$tmp/out")" = "$tmp/run/report.html" ] || fail "printed path: $(cat "$tmp/out")"
H="$tmp/run/report.html"
[ -s "$H" ] || fail "no report.html"
grep -q '<svg' "$H" || fail "no SVG figure"
grep -q 'id="comparisons"' "$H" || fail "no comparisons section"
grep -qi '<script' "$H" && fail "script in the report"
grep -Eq '(src|href)="(https?:)?//' "$H" && fail "remote reference"
python3 - "$tmp/run" <<'PY' || fail "a referenced file is missing"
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
"$binpick" render --scenario "$SC" --seed 3 --index 1 --criterion paper,centroid \
  --out "$tmp/run/snapshots/trial_000001" --width 96 --height 72 > /dev/null || fail "render"
"$binpick" report "$tmp/run" > /dev/null || fail "report with snapshots"
grep -q 'snapshots/trial_000001/top.png' "$H" || fail "snapshot not linked"
"$binpick" report "$tmp/run" --embed-images > /dev/null || fail "report --embed-images"
grep -q 'data:image/png;base64,' "$H" || fail "no embedded image"
grep -q 'src="snapshots/' "$H" && fail "file reference left with --embed-images"

# Not a run folder: exit 2, one line.
mkdir -p "$tmp/empty"
"$binpick" report "$tmp/empty" > /dev/null 2> "$tmp/err"
[ $? -eq 2 ] || fail "empty folder: exit status"
[ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "empty folder: $(cat "$tmp/err")"
[ ! -e "$tmp/empty/report.html" ] || fail "report written for an empty folder"
echo "report CLI: ok"
