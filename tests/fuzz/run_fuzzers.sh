#!/usr/bin/env bash
# Builds the fuzz targets (clang++, EMMA_FUZZ, in build-fuzz/) when needed, seeds their corpora and runs each
# for SECONDS (default 60), one after the other, printing executions and findings per target.
#
#   tests/fuzz/run_fuzzers.sh [SECONDS]
#
# Environment: FUZZ_TARGETS (default: all six), FUZZ_BUILD_DIR (default build-fuzz), JOBS (build, default 2).
# Corpora grow in $FUZZ_BUILD_DIR/corpus/<target>; a finding is written as
# $FUZZ_BUILD_DIR/findings/<target>-crash-<sha1> (or -leak-, -timeout-, -oom-), logs beside it.
# Exit status: 0 when no target found anything, 1 otherwise, 2 when the build fails.
# Replay one finding: build-fuzz/bin/<target> FILE
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
seconds="${1:-60}"
build="${FUZZ_BUILD_DIR:-build-fuzz}"
read -r -a targets <<<"${FUZZ_TARGETS:-fuzz_manifest fuzz_scenario fuzz_suite fuzz_urdf fuzz_poses_csv fuzz_octomap}"

if [ ! -f "$build/CMakeCache.txt" ]; then
  # -O1 and line tables: the sanitizers' recommended level, and file:line in their reports.
  cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DEMMA_FUZZ=ON -DEMMA_WARNINGS_AS_ERRORS=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" >/dev/null
fi
cmake --build "$build" -j "${JOBS:-2}" >"$build/build.log" 2>&1 || { tail -30 "$build/build.log"; exit 2; }
tests/fuzz/seed_corpus.sh "$build/corpus" "$build" >/dev/null
mkdir -p "$build/findings"
# The targets' sandboxes go here, so a crash (which skips their clean-up) leaves nothing in /tmp.
TMPDIR="$(cd "$build" && pwd)/sandbox"
export TMPDIR

found=0
for target in "${targets[@]}"; do
  mkdir -p "$TMPDIR"
  log="$build/findings/$target.log"
  marker="$build/findings/.$target.start"
  touch "$marker"
  start=$SECONDS
  status=0
  # A world may take its default memory_budget_mb (2048) while it loads: 2 GB of terrain takes 13 s under
  # the sanitizers. Beyond 30 s an input hangs, beyond 3 GB a parser is out of bounds.
  "$build/bin/$target" "$build/corpus/$target" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=3072 \
    -artifact_prefix="$build/findings/$target-" -print_final_stats=1 >"$log" 2>&1 || status=$?
  rm -rf "$TMPDIR"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  new=$(find "$build/findings" -name "$target-*" ! -name '*.log' -newer "$marker")
  if [ "$status" -ne 0 ] || [ -n "$new" ]; then
    found=1
    echo "$target: ${execs:-?} executions in $((SECONDS - start)) s, FINDING (exit $status):" \
      "$(grep -a -m1 -E '^==[0-9]+==ERROR|^SUMMARY|deadly signal|terminate called' "$log" || true)"
    [ -z "$new" ] || while read -r file; do echo "  $file"; done <<<"$new"
  else
    echo "$target: ${execs:-?} executions in $((SECONDS - start)) s, no findings"
  fi
done
exit "$found"
