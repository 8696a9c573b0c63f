#!/bin/sh
# A planner that sleeps a second (wall time, almost no CPU time), then replies with no grasp.
cat >/dev/null
sleep 1
echo '{"grasps": []}'
