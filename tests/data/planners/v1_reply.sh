#!/bin/sh
# A protocol-1 planner that says so in its reply: its v2-looking keys (an "info" that is
# not an object, a negative pre_grasp_opening) are ignored by v1 rules.
cat >/dev/null
cat <<'REPLY'
{"protocol": "binpick-planner/1", "info": "ignored", "grasps": [
  {"position": [0.01, -0.02, 0.015], "approach": [0, 0, -1], "closing": [0, 1, 0],
   "opening": 0.04, "score": 0.9, "pre_grasp_opening": -1}
]}
REPLY
