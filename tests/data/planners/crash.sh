#!/bin/sh
# A planner that dies of a segmentation fault after reading its request.
cat > /dev/null
echo "about to crash" >&2
kill -SEGV $$
