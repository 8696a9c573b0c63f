#!/bin/sh
# A planner that prints something that is not JSON.
cat > /dev/null
echo "grasp at 0.1 0.2, trust me"
