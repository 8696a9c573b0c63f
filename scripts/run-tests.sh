#!/usr/bin/env bash
# CI: sets everything up, then builds and runs the test suite twice, a Release build and an
# AddressSanitizer + UndefinedBehaviorSanitizer build (warnings are errors in both; a
# sanitizer report aborts the test that hit it), then builds the libFuzzer targets with
# clang and runs each for BINPICK_FUZZ_SECONDS (default 15) on its committed corpus.
# BINPICK_CI_SKIP_FUZZ=1 leaves the fuzzers out. Prints the time of each stage.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
jobs=$(nproc)
export BINPICK_WARNINGS_AS_ERRORS=ON
stage_start=$SECONDS
stage() {  # name: prints the time since the previous stage
  echo "== $1: $((SECONDS - stage_start)) s"
  stage_start=$SECONDS
}

bash "$root/scripts/build.sh"
ctest --test-dir "$root/build" --output-on-failure -j "$jobs"
stage "Release build and tests"

bash "$root/scripts/build.sh" --sanitize
# Every binpick source in the sanitizer build is compiled with both sanitizers, without
# recovery (a UBSan report is fatal, not a line in the log) and with warnings as errors.
python3 - "$root/build-asan/compile_commands.json" <<'PY'
import json, sys
bad = []
for c in json.load(open(sys.argv[1])):
    cmd = c.get("command", " ".join(c.get("arguments", [])))
    for flag in ("-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-Werror"):
        if flag not in cmd.split():
            bad.append(f"{c['file']}: no {flag}")
if bad:
    sys.exit("sanitizer build flags missing:\n" + "\n".join(bad[:20]))
PY
# And those flags do stop a program at its first undefined behaviour (a signed overflow).
probe=$(mktemp -d)
printf '#include <climits>\nint main(int argc, char**) { int x = INT_MAX - 1 + argc; return x + argc > 0; }\n' \
  >"$probe/ub.cc"
c++ -fsanitize=address,undefined -fno-sanitize-recover=all -O1 "$probe/ub.cc" -o "$probe/ub"
if "$probe/ub" 2>"$probe/err"; then
  echo "UBSan probe: signed overflow did not stop the program"; exit 1
fi
grep -q "runtime error: signed integer overflow" "$probe/err" ||
  { echo "UBSan probe: no report: $(cat "$probe/err")"; exit 1; }
rm -rf "$probe"
# The sanitizer stage runs the code's tests; the tests of the packaging around it (the
# installed tree, the documentation's examples, the Slurm scripts, the browser, Python) run
# in the Release stage only.
asan_skip='^(slurm|browser|python|packaging)$'
LSAN_OPTIONS=suppressions="$root/tests/lsan.supp" \
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:halt_on_error=1 \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$root/build-asan" --output-on-failure -j "$jobs" -LE "$asan_skip"
stage "ASan + UBSan build and tests"

if [ "${BINPICK_CI_SKIP_FUZZ:-0}" != 1 ]; then
  # Only the fuzz targets and the two libraries they link (binpick_core, binpick_sim) are
  # built, at -O1 with line tables only (file:line in reports, a fraction of the compile
  # time of -O2 -g); tests stay configured so that the fuzz.* ctest entries exist.
  fuzz_build="$root/build-fuzz-ci"
  cmake -S "$root" -B "$fuzz_build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DBINPICK_FUZZ=ON -DBINPICK_BUILD_TESTS=ON -DBINPICK_BUILD_BENCH=OFF \
    -DBINPICK_FUZZ_SECONDS="${BINPICK_FUZZ_SECONDS:-15}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" >/dev/null
  fuzz_targets=()
  for f in "$root"/fuzz/*_fuzz.cc; do fuzz_targets+=("$(basename "$f" .cc)"); done
  cmake --build "$fuzz_build" -j "$jobs" --target "${fuzz_targets[@]}"
  stage "fuzz build (clang)"
  ctest --test-dir "$fuzz_build" -R '^fuzz\.' --output-on-failure -j "$jobs"
  stage "fuzz runs"
fi
