#!/usr/bin/env bash
# Builds the libFuzzer targets (perf/fuzz/CMakeLists.txt, clang) into build-fuzz/ and runs
# every one of them (docs/fuzzing.md).
#
#   perf/fuzz/run.sh                  each target for 1,000,000 executions (the full mode)
#   perf/fuzz/run.sh --runs N         each target for N executions
#   perf/fuzz/run.sh --smoke SECONDS  each target for SECONDS (CI: --smoke 60)
#   options: -j N (targets at a time, default 2), --seed N (libFuzzer's -seed, default 1;
#            0 = a new one each run), --update-corpus (merge the new inputs into the committed
#            corpora, minimised), --no-build, TARGET... (default: all)
#
# With a fixed seed a run is reproducible: libFuzzer mutates the same inputs in the same order,
# so the CI smoke (seed 1, 60 s) repeats the first minute of a full run with seed 1, and a
# green full run means a green smoke. Exploration: --seed 0, or other seeds.
#
# Prints per target the executions, the seconds, the corpus size and the result; exits 1 when
# any target crashed, leaked, hung, hit a sanitizer report or broke a parser promise. New
# inputs go to $GAZEFLOW_FUZZ_WORK/<target>/corpus, crash inputs and logs to
# $GAZEFLOW_FUZZ_WORK/<target>/ (default build-fuzz/work): the committed corpus is left alone.
# A crash worth keeping: minimise it (the log says how) and add it to perf/fuzz/regressions/.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${GAZEFLOW_FUZZ_BUILD:-$root/build-fuzz}
work=${GAZEFLOW_FUZZ_WORK:-$build/work}

runs=1000000
seed=1
seconds=
jobs=2
update=0
do_build=1
targets=()
while [ $# -gt 0 ]; do
  case $1 in
    --smoke) seconds=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    -j) jobs=$2; shift 2 ;;
    --update-corpus) update=1; shift ;;
    --no-build) do_build=0; shift ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "run.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$here"/*_fuzz.cc; do n=$(basename "$f" _fuzz.cc); targets+=("$n"); done
fi

if [ $do_build = 1 ]; then
  t0=$(date +%s)
  if [ ! -f "$build/build.ninja" ]; then
    CC=${CC:-clang} CXX=${CXX:-clang++} cmake -S "$here" -B "$build" -G Ninja >/dev/null
  fi
  cmake --build "$build" >"$build/build.log" 2>&1 || { cat "$build/build.log" >&2; exit 1; }
  echo "built the fuzzers in $(( $(date +%s) - t0 )) s ($build)"
fi

# A small quarantine: OpenCV's FileStorage and imread free large blocks on every input, and the
# default 256 MB quarantine makes each run fault in fresh pages (4x slower); a use after free
# of a recent block is still caught.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:quarantine_size_mb=4:detect_stack_use_after_return=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
if [ -f "$here/lsan.supp" ]; then
  export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$here/lsan.supp:print_suppressions=0}
fi

# One target: runs it, then writes work/<name>/result ("execs seconds corpus cov result").
run_one() {
  local name=$1 dir=$work/$1
  mkdir -p "$dir/corpus" "$dir/artifacts"
  local args=(-artifact_prefix="$dir/artifacts/" -timeout=10 -rss_limit_mb=2048
              -max_len=8192 -print_final_stats=1 -close_fd_mask=1 -seed="$seed")
  [ -f "$here/$name.dict" ] && args+=(-dict="$here/$name.dict")
  if [ -n "$seconds" ]; then args+=(-max_total_time="$seconds"); else args+=(-runs="$runs"); fi
  local seeds=()
  [ -d "$here/corpus/$name" ] && seeds+=("$here/corpus/$name")
  [ -d "$here/regressions/$name" ] && seeds+=("$here/regressions/$name")
  local t0 t1 rc=0
  t0=$(date +%s.%N)
  "$build/${name}_fuzz" "${args[@]}" "$dir/corpus" "${seeds[@]}" >"$dir/log" 2>&1 || rc=$?
  t1=$(date +%s.%N)
  local execs cov corp result=ok
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log" | tail -1)
  [ -n "$execs" ] || execs=$(grep -o '^#[0-9]*' "$dir/log" | tail -1 | tr -d '#')
  cov=$(grep -o 'cov: [0-9]*' "$dir/log" | tail -1 | awk '{print $2}')
  corp=$(grep -o 'corp: [0-9]*' "$dir/log" | tail -1 | awk '{print $2}')
  if [ $rc -ne 0 ] || grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|==gazeflow-fuzz==' "$dir/log"; then
    result="FAILED(rc=$rc:$(grep -oE 'ERROR: [A-Za-z]+: [a-z-]+|runtime error|==gazeflow-fuzz==' "$dir/log" | head -1 | tr ' ' '_'))"
  fi
  if [ $update = 1 ] && [ "$result" = ok ] && [ -d "$here/corpus/$name" ]; then
    "$build/${name}_fuzz" -merge=1 -max_len=8192 "$here/corpus/$name" "$dir/corpus" >>"$dir/log" 2>&1 || true
  fi
  printf '%s %.0f %s %s %s\n' "${execs:-0}" "$(awk "BEGIN{print $t1 - $t0}")" "${corp:-?}" "${cov:-?}" "$result" >"$dir/result"
}

mkdir -p "$work"
rm -f "$work"/*/result
t_all=$(date +%s)
running=0
for name in "${targets[@]}"; do
  [ -x "$build/${name}_fuzz" ] || { echo "run.sh: no fuzzer $name" >&2; exit 2; }
  run_one "$name" &
  running=$((running + 1))
  if [ $running -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
done
wait || true

status=0
printf '\n%-12s %12s %8s %8s %6s  %s\n' target executions seconds corpus cov result
for name in "${targets[@]}"; do
  read -r execs secs corp cov result <"$work/$name/result" || { execs=0 secs=0 corp=? cov=? result=FAILED; }
  printf '%-12s %12s %8s %8s %6s  %s\n' "$name" "$execs" "$secs" "$corp" "$cov" "$result"
  if [ "$result" != ok ]; then
    status=1
    echo "    log: $work/$name/log" >&2
    ls "$work/$name/artifacts"/* 2>/dev/null | sed 's/^/    input: /' >&2 || true
  fi
done
echo "all targets in $(( $(date +%s) - t_all )) s; new inputs and artifacts under $work"
exit $status
