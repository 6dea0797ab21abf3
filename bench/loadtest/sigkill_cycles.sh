#!/usr/bin/env bash
# Issue 11's durability run: CYCLES times, a server (forked, on one database file) starts, plans
# what its start re-queued, answers one replan, then is put under load — a client posting
# missions into a queue of 1 kept full, one posting telemetry, one replanning — and is killed with
# SIGKILL after 0.2-0.8 s. A last start then checks every acknowledged mission (there, and
# planned: none failed), telemetry sample and replan (replayed byte for byte). Prints the
# acknowledged / lost / failed counts; exits non-zero on any loss. It is the server test
# ServerSigkill.CyclesUnderLoad* (tests/server/sigkill_test.cpp), which CI runs with 10 cycles.
#   bench/loadtest/sigkill_cycles.sh [BUILD_DIR] [CYCLES]   (default: build 100)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
cycles=${2:-100}
out=$(mktemp)
trap 'rm -f "$out"' EXIT
status=0
WAVERLEY_SIGKILL_CYCLES=$cycles "$build/bin/server_tests" \
  --gtest_filter='ServerSigkill.CyclesUnderLoadLoseAndFailNothingAcknowledged' >"$out" 2>&1 ||
  status=$?
grep -E '^sigkill cycles|^answers|Failure|acknowledged mission|\[  (PASSED|FAILED) ' "$out" || cat "$out"
exit "$status"
