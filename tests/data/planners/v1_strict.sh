#!/bin/sh
# A protocol-1 planner that insists on "binpick-planner/1" in the request (as the suite's
# planner did before protocol 2) and replies with two fixed grasps.
request=$(cat)
case "$request" in
  *'"protocol":"binpick-planner/1"'*) ;;
  *) echo "no protocol in the request" >&2; exit 3 ;;
esac
png=$(printf '%s' "$request" | sed -n 's/.*"depth_png":"\([^"]*\)".*/\1/p')
[ -f "$png" ] || { echo "depth.png missing: $png" >&2; exit 4; }
cat <<'REPLY'
{"grasps": [
  {"position": [0.01, -0.02, 0.015], "approach": [0, 0, -2], "closing": [0, 1, 0],
   "opening": 0.04, "score": 0.9, "comment": "extra keys are ignored"},
  {"position": [0.1, 0.1, 0.02], "approach": [0.7071, 0, -0.7071], "closing": [0, 1, 0],
   "opening": 0.05, "score": 0.5}
]}
REPLY
