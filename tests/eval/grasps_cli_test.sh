#!/usr/bin/env bash
# End-to-end: `binpick grasps` and `binpick criteria`. $1 = binpick, $2 = source dir.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# 1. JSON out, best first, the binding fields, and an SVG (the overhanging model, under
# which the L has four grasps; the paper's rule leaves two).
"$bin" grasps --silhouette "$src/examples/silhouettes/l_bracket.json" --top 3 --min-jaw-overlap 0 \
  --svg "$tmp/l.svg" > "$tmp/l.json"
python3 - "$tmp/l.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
g = d["grasps"]
assert len(g) == 3, len(g)
for x in g:
    for k in ("type", "aperture", "center", "theta", "theta_range", "delta_range", "contacts", "score"):
        assert k in x, k
    assert x["type"] in ("trapezoid", "triangle", "butterfly", "tunnel")
    assert len(x["center"]) == 2 and len(x["theta_range"]) == 2 and len(x["delta_range"]) == 2
    assert len(x["contacts"]) == 2 and all(len(c) == 2 and len(c[0]) == 2 for c in x["contacts"])
    assert 0 < x["aperture"] <= 0.12
scores = [x["score"] for x in g]
assert scores == sorted(scores, reverse=True), scores
PY
grep -q "<svg" "$tmp/l.svg" || fail "no svg"
python3 -c "import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])" "$tmp/l.svg" || fail "svg not well-formed"

# 2. Options change the result: a 0.05 opening keeps only the 0.02 grasps of the L.
"$bin" grasps --silhouette "$src/examples/silhouettes/l_bracket.json" --max-opening 0.05 --min-jaw-overlap 0 \
  --criterion tolerance > "$tmp/narrow.json"
python3 -c "
import json,sys; g=json.load(open(sys.argv[1]))['grasps']
assert len(g)==2 and all(abs(x['aperture']-0.02)<1e-9 for x in g), g" "$tmp/narrow.json"

# 2b. The finger rule: on u_channel.json the trapezoid across the 6 cm outer sides (w 0.1)
# has a delta_range of l - L = 3 cm under the paper's rule (the default), l + L - 2M with
# --min-jaw-overlap M (9 cm at M = 0: down to a jaw touching one corner).
U="$src/examples/silhouettes/u_channel.json"
for m in paper 0 0.01; do
  if [ "$m" = paper ]; then want=0.03; opt=(); else opt=(--min-jaw-overlap "$m"); fi
  [ "$m" = 0 ] && want=0.09
  [ "$m" = 0.01 ] && want=0.07
  "$bin" grasps --silhouette "$U" "${opt[@]}" > "$tmp/u.json"
  python3 -c "
import json,sys; g=json.load(open(sys.argv[1]))['grasps']
w=[x['delta_range'][1]-x['delta_range'][0] for x in g if abs(x['aperture']-0.1)<1e-9]
assert len(w)==1 and abs(w[0]-float(sys.argv[2]))<1e-9, (sys.argv[3], w)" "$tmp/u.json" "$want" "$m"
done

# 3. criteria lists the built-ins as JSON.
"$bin" criteria > "$tmp/c.json"
python3 -c "
import json,sys; c=[x['name'] for x in json.load(open(sys.argv[1]))['criteria']]
assert {'paper','tolerance','centroid','inertia'} <= set(c), c" "$tmp/c.json"

# 4. Bad input: exit 2, one message naming the file/option/value, no SVG written.
expect_error() {  # expected-substring, then the command
  local want=$1; shift
  set +e
  "$@" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "exit $rc (want 2) for: $* ($(cat "$tmp/err"))"
  grep -q -- "$want" "$tmp/err" || fail "message lacks '$want': $(cat "$tmp/err")"
  [ ! -e "$tmp/bad.svg" ] || fail "svg written on error: $*"
  [ ! -s "$tmp/out" ] || fail "stdout not empty on error: $*"
}
echo '{"contours":[{"points":[[0,0],[1,0],[0,1],[1,1]],"closed":true}]}' > "$tmp/cross.json"
expect_error "cross.json" "$bin" grasps --silhouette "$tmp/cross.json" --svg "$tmp/bad.svg"
expect_error "crosses" "$bin" grasps --silhouette "$tmp/cross.json" --svg "$tmp/bad.svg"
echo '{"contours":[{"points":[[0,0],[1,0]],"closed":true}]}' > "$tmp/few.json"
expect_error "at least 3" "$bin" grasps --silhouette "$tmp/few.json" --svg "$tmp/bad.svg"
echo '{"contours":[{"points":[[0,0],[1,"x"],[0,1]],"closed":true}]}' > "$tmp/type.json"
expect_error "type.json" "$bin" grasps --silhouette "$tmp/type.json" --svg "$tmp/bad.svg"
expect_error "nope.json" "$bin" grasps --silhouette "$tmp/nope.json" --svg "$tmp/bad.svg"
L="$src/examples/silhouettes/l_bracket.json"
expect_error "--finger-length" "$bin" grasps --silhouette "$L" --finger-length -1 --svg "$tmp/bad.svg"
expect_error "'nan'" "$bin" grasps --silhouette "$L" --max-opening nan --svg "$tmp/bad.svg"
expect_error "--friction" "$bin" grasps --silhouette "$L" --friction -0.5 --svg "$tmp/bad.svg"
expect_error "--min-jaw-overlap" "$bin" grasps --silhouette "$L" --min-jaw-overlap -0.01 --svg "$tmp/bad.svg"
expect_error "--finger-thickness" "$bin" grasps --silhouette "$L" --finger-thickness 0 --svg "$tmp/bad.svg"
expect_error "'1e-310' is out of the range of a normal double" "$bin" grasps --silhouette "$L" --finger-length 1e-310 --svg "$tmp/bad.svg"
expect_error "'1e400' is out of the range" "$bin" grasps --silhouette "$L" --max-opening 1e400 --svg "$tmp/bad.svg"
expect_error "'abc'" "$bin" grasps --silhouette "$L" --top abc --svg "$tmp/bad.svg"
expect_error "unknown criterion 'best'" "$bin" grasps --silhouette "$L" --criterion best --svg "$tmp/bad.svg"
echo "grasps_cli_test: ok"
