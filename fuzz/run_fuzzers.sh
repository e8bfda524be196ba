#!/usr/bin/env bash
# Builds the libFuzzer targets (build-fuzz, clang++ -fsanitize=fuzzer,address,undefined) and runs each for SECONDS,
# one after the other under nice, from a seed corpus: fuzz/seeds/TARGET, the inputs kept in fuzz/regressions/TARGET,
# and the files of data/ of that kind (meshes up to 64 KiB, the example scenes). New
# inputs accumulate in build-fuzz/corpus/TARGET across runs; crashes, hangs (an input over 10 s) and leaks are
# written to build-fuzz/crashes/TARGET/, each run's log to build-fuzz/fuzz-logs/TARGET.log.
#
#   fuzz/run_fuzzers.sh SECONDS [scene obj off ply stl]
#
# Prints one line per target (executions, seconds, corpus size, crash files) and exits 1 when any target crashed.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

secs=${1:?usage: fuzz/run_fuzzers.sh SECONDS [scene obj off ply stl]}
shift
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(scene obj off ply stl)
out=${PHONGCL_FUZZ_BUILD:-build-fuzz}

if [[ ! -f $out/CMakeCache.txt ]]; then
  cmake -S . -B "$out" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DPHONGCL_FUZZ=ON \
        -DPHONGCL_BUILD_TESTS=OFF >/dev/null
fi
nice cmake --build "$out" --target fuzzers -j2 >/dev/null

failed=0
for t in "${targets[@]}"; do
  seeds=$out/seeds/$t corpus=$out/corpus/$t crashes=$out/crashes/$t log=$out/fuzz-logs/$t.log
  rm -rf "$seeds"
  mkdir -p "$seeds" "$corpus" "$crashes" "$(dirname "$log")"
  cp fuzz/seeds/"$t"/* "$seeds"/ 2>/dev/null || true
  cp fuzz/regressions/"$t"/* "$seeds"/ 2>/dev/null || true
  if [[ $t == scene ]]; then
    cp data/scenes/*.json "$seeds"/
  else
    find data -name "*.$t" -size -64k -exec cp {} "$seeds"/ \;
  fi
  status=0
  nice "$out/fuzz/fuzz_$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
       -dict="fuzz/$t.dict" -artifact_prefix="$crashes/" -print_final_stats=1 "$corpus" "$seeds" >"$log" 2>&1 ||
    status=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  took=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  found=$(find "$crashes" -type f | wc -l)
  echo "fuzz_$t: ${execs:-?} executions in ${took:-$secs} s, corpus $(find "$corpus" -type f | wc -l) inputs," \
       "exit $status, $found crash/hang file(s) in $crashes"
  [[ $status -eq 0 && $found -eq 0 ]] || failed=1
done
exit $failed
