#!/bin/bash
# Real-browser test: a tiny run with snapshots and replays, its report, both pages loaded
# in Debian's headless chromium by check_pages.mjs (playwright-core from
# tools/browser/node_modules: scripts/setup.sh installs it). Exit 77 (skipped) when
# chromium, node or the node modules are missing.
# $1 = binpick executable, $2 = source dir, $3 = output folder (screenshots, the run).
set -u
BIN=$1
SRC=$2
OUT=$3
MODULES="$SRC/tools/browser"
fail() { echo "FAIL: $*" >&2; exit 1; }
for need in /usr/bin/chromium "$(command -v node || echo /nonexistent/node)" \
            "$MODULES/node_modules/playwright-core/package.json"; do
  [ -e "$need" ] || { echo "skipped: $need is missing (scripts/setup.sh installs it)"; exit 77; }
done
rm -rf "$OUT"
mkdir -p "$OUT"
SC="$SRC/tests/data/trials_tiny.json"
"$BIN" trials --scenario "$SC" --trials 6 --seed 1 --threads 2 --criteria paper,centroid \
  --snapshots 1 --replay --out "$OUT/run" > "$OUT/trials.log" 2>&1 || fail "trials: $(tail -3 "$OUT/trials.log")"
"$BIN" report "$OUT/run" > /dev/null || fail "report"
REPLAY="$OUT/run/snapshots/trial_000000/replay.html"
[ -s "$REPLAY" ] || fail "no $REPLAY"
node "$SRC/tests/browser/check_pages.mjs" --modules "$MODULES" --out "$OUT/screenshots" \
  --report "$OUT/run/report.html" --replay "$REPLAY" || fail "browser checks"
echo "screenshots in $OUT/screenshots"
