#!/usr/bin/env bash
# Builds the libFuzzer targets (preset "fuzz": clang, ASan + UBSan) and runs each one for a bounded
# time on a copy of its seed corpus (fuzz/corpus/<target>), so the repository's seeds stay as
# they are. A crash, leak or sanitizer report fails the run and leaves the input that caused it
# in build/fuzz/findings/<target>/.
#   scripts/fuzz.sh              every target, 10 s each (what CI runs)
#   scripts/fuzz.sh 600 eaf npy  the named targets, 600 s each (longer local runs)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds="${1:-10}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(npy_header npy_matrix label_file mapping dataset_json model_json annotation_json
           review_json suggestions_json vlm_answer eaf track_tables)
fi

[ -f build/fuzz/build.ninja ] || cmake --preset fuzz
cmake --build --preset fuzz -- -j"$(nproc)"

work=build/fuzz/runs
findings=build/fuzz/findings
rm -rf "$work"
failed=0
printf '%-18s %12s %10s  %s\n' target executions corpus result
for t in "${targets[@]}"; do
  mkdir -p "$work/$t" "$findings/$t"
  cp -r "fuzz/corpus/$t/." "$work/$t/"
  log="$work/$t.log"
  if build/fuzz/fuzz/fuzz_"$t" -max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="$findings/$t/" \
       "$work/$t" >"$log" 2>&1; then
    result=ok
  else
    result="FAILED (see $log)"
    failed=1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  size=$(find "$work/$t" -type f | wc -l)
  printf '%-18s %12s %10s  %s\n' "$t" "${runs:-?}" "$size" "$result"
done
exit $failed
