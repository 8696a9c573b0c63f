#!/bin/sh
# A protocol-1 planner that insists on "binpick-planner/1" in the request (as the suite's
# planner did before protocol 2); then replies as good.sh does.
request=$(cat)
case "$request" in
  *'"protocol":"binpick-planner/1"'*) ;;
  *) echo "no protocol in the request" >&2; exit 3 ;;
esac
printf '%s' "$request" | exec sh "$(dirname "$0")/good.sh"
