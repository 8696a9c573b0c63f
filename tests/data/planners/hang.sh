#!/bin/sh
# A planner that never replies; its child's pid goes to $BINPICK_PLANNER_PIDFILE.
sleep 600 &
[ -n "$BINPICK_PLANNER_PIDFILE" ] && echo $! > "$BINPICK_PLANNER_PIDFILE"
wait
