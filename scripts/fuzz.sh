#!/usr/bin/env bash
# Fuzzes the harnesses in fuzz/ with libFuzzer (clang), one after another, each on its corpus for
# N seconds, then merges the inputs that found new coverage back into fuzz/corpus/<target>
# (commit them: CI replays the corpus as the tests fuzz_replay.*). Findings (crashes, sanitizer
# reports, timeouts) are written to build-fuzz/artifacts/<target>/ and stop the script.
#   scripts/fuzz.sh [--seconds N] [TARGET...]    default: 600 s, every harness
# Runs under nice: the fuzzer takes one core for as long as it runs.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=600
targets=()
while (($#)); do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
((${#targets[@]})) || targets=(mission vessel replan telemetry command top http_request)

# libFuzzer comes with Debian's clang; the normal build and CI do not need it.
if ! command -v clang++ >/dev/null; then
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends clang
fi
scripts/install-deps.sh

build_dir=build-fuzz
# -O1 -g1: the sanitizers' recommendation; the project's -Werror is for GCC's warnings.
CC=clang CXX=clang++ scripts/configure.sh "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" -DWAVERLEY_FUZZ=ON -DWAVERLEY_WERROR=OFF \
  -DWAVERLEY_BUILD_TESTS=OFF -DWAVERLEY_BUILD_BENCH=OFF
nice -n 19 cmake --build "$build_dir" --target "${targets[@]/#/fuzz_}"

for t in "${targets[@]}"; do
  corpus=fuzz/corpus/$t
  work=$build_dir/work/$t
  artifacts=$build_dir/artifacts/$t
  mkdir -p "$work" "$artifacts"
  echo "== $t: ${seconds} s on $corpus" >&2
  # New inputs go to $work (first directory); the corpus is only read.
  nice -n 19 "$build_dir/bin/fuzz_$t" -max_total_time="$seconds" -timeout=25 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "$work" "$corpus" 2>&1 |
    tee "$build_dir/fuzz-$t.log" | grep -E '^(#[0-9]+[[:space:]]+(INITED|DONE)|stat::|==[0-9]+==ERROR|SUMMARY)' >&2
  # Keep only the inputs that reach new edges (not new hit counts: that would keep hundreds
  # more files) beyond what the corpus reaches already.
  nice -n 19 "$build_dir/bin/fuzz_$t" -merge=1 -use_counters=0 "$corpus" "$work" 2>&1 |
    tail -n 1 >&2
done
