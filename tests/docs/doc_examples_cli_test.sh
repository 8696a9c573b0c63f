#!/usr/bin/env bash
# Documentation that runs: every shell example in README.md and docs/*.md is executed here.
# Rules the docs follow (this test enforces them):
#   - every fenced block names its language; ```text is a synopsis or an output, never run;
#   - a ```sh or ```bash block is run, line by line as one script (set -e), from a scratch
#     folder that mirrors the source tree (scenarios/, models/, examples/, scripts/), with
#     `binpick` on PATH (and build/eval/binpick pointing at it); trial counts are capped at
#     2 (`--trials N` runs min(N, 2)) so the suite stays short;
#   - the ```python blocks of one page run in order as one program (later blocks use what
#     earlier ones made), with build/python (the module) on PYTHONPATH;
#   - a block whose first line is `# not runnable here: REASON` is skipped and listed.
# $1 = binpick executable, $2 = source dir.
set -u
binpick="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
py=/usr/bin/python3

mkdir -p "$tmp/bin" "$tmp/work/build/eval"
cat >"$tmp/bin/binpick" <<WRAP
#!/usr/bin/env bash
# Caps --trials at 2; everything else is passed through unchanged.
args=()
while [ \$# -gt 0 ]; do
  case "\$1" in
    --trials) args+=("\$1"); shift; if [ "\${1:-0}" -gt 2 ] 2>/dev/null; then args+=(2); else args+=("\$1"); fi ;;
    --trials=*) n="\${1#--trials=}"; if [ "\$n" -gt 2 ] 2>/dev/null; then args+=(--trials=2); else args+=("\$1"); fi ;;
    *) args+=("\$1") ;;
  esac
  shift
done
exec "$binpick" "\${args[@]}"
WRAP
chmod +x "$tmp/bin/binpick"
ln -s "$tmp/bin/binpick" "$tmp/work/build/eval/binpick"
for d in scenarios models examples scripts tests; do ln -s "$src/$d" "$tmp/work/$d"; done
build_dir="$(dirname "$(dirname "$binpick")")"
[ ! -d "$build_dir/python" ] || ln -s "$build_dir/python" "$tmp/work/build/python"
export PATH="$tmp/bin:$PATH" BINPICK_SOURCE_DIR="$src"

"$py" - "$src" "$tmp/blocks" <<'PY'
import glob, os, re, sys
src, out = sys.argv[1], sys.argv[2]
os.makedirs(out)
files = [os.path.join(src, "README.md")] + sorted(glob.glob(os.path.join(src, "docs", "*.md")))
bad, n = [], 0
for f in files:
    text = open(f).read()
    rel = os.path.relpath(f, src)
    for m in re.finditer(r"^```([^\n]*)\n(.*?)^```", text, re.S | re.M):
        lang, body = m.group(1).strip(), m.group(2)
        line = text[:m.start()].count("\n") + 1
        if not lang:
            bad.append(f"{rel}:{line}: a fenced block without a language (sh, text, json, ...)")
            continue
        if lang == "python":
            if body.startswith("# not runnable here:"):
                continue
            py = os.path.join(out, os.path.basename(f) + ".py")
            first = not os.path.exists(py)
            with open(py, "a") as o:
                o.write(f"# {rel}:{line}\n" if first else f"\n# {rel}:{line}\n")
                o.write(body)
            continue
        if lang not in ("sh", "bash"):
            continue
        n += 1
        with open(os.path.join(out, f"{n:03d}.sh"), "w") as o:
            o.write(f"# {rel}:{line}\n{body}")
    # A command shown as an indented block escapes the rules: not allowed.
    lines = text.split("\n")
    for i, l in enumerate(lines):
        if re.match(r"    (\$ )?(binpick|build/eval/binpick|bash|scripts/|ctest|cmake) ", l):
            inside = sum(1 for x in lines[:i] if x.startswith("```")) % 2 == 1
            if not inside:
                bad.append(f"{rel}:{i + 1}: a command in an indented block: fence it")
if bad:
    sys.exit("\n".join(bad))
PY
[ $? -eq 0 ] || { echo "FAIL: docs break the rules above" >&2; exit 1; }

ran=0 skipped=0 failed=0
for block in "$tmp"/blocks/*.sh; do
  where=$(head -1 "$block" | cut -c3-)
  if sed -n 2p "$block" | grep -q '^# not runnable here:'; then
    skipped=$((skipped + 1)); echo "skipped $where: $(sed -n 2p "$block" | cut -c22-)"; continue
  fi
  rm -rf "$tmp/work/runs" "$tmp/work/out"
  if (cd "$tmp/work" && bash -e "$block" >"$tmp/log" 2>&1); then
    ran=$((ran + 1)); echo "ran $where"
  else
    failed=$((failed + 1)); echo "FAIL: $where" >&2; tail -15 "$tmp/log" >&2
  fi
done
for program in "$tmp"/blocks/*.md.py; do
  [ -e "$program" ] || continue
  where=$(head -1 "$program" | cut -c3-)
  if [ ! -e "$tmp/work/build/python" ]; then
    skipped=$((skipped + 1)); echo "skipped the Python blocks of ${where%%:*}: no module built"; continue
  fi
  if (cd "$tmp/work" && PYTHONPATH="$tmp/work/build/python" /usr/bin/python3 "$program" >"$tmp/log" 2>&1); then
    ran=$((ran + 1)); echo "ran the Python blocks of ${where%%:*}"
  else
    failed=$((failed + 1)); echo "FAIL: the Python blocks of ${where%%:*}" >&2; tail -15 "$tmp/log" >&2
  fi
done
echo "doc examples: $ran ran, $skipped not runnable here, $failed failed"
[ "$failed" -eq 0 ] && [ "$ran" -gt 0 ]
