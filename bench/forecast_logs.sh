#!/usr/bin/env bash
# The forecaster's training and held-out logs (docs/performance.md, "Energy forecaster"):
# `waverley sim` on the four examples with a drawn vessel, gusts and sensor noise.
#   training: seeds 1-10 of each, wind (s mod 4) + 2 m/s from 47 s mod 360 degrees, gust std
#             0.1-0.9 m/s (40 logs);
#   held out: seeds 101-103 of each, wind from 31 s mod 360 degrees (12 logs, never trained on).
# Usage: bench/forecast_logs.sh BUILD_DIR OUT_DIR   (about 4 minutes on 2 cores)
set -euo pipefail
if [[ $# -ne 2 || $1 == -h || $1 == --help ]]; then
  sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'
  exit $(( $# == 2 ? 0 : 2 ))
fi
build=$1 out=$2
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out/train" "$out/held"
fly() {  # mission seed wind_speed from_deg gust dir
  "$build/bin/waverley" sim --mission "$here/examples/missions/waverley-$1.geojson" \
    --samples 500 --scenarios 200 --seed "$2" --wind "$3,$4,$5" --quiet --out "$6" > /dev/null
}
n=0
for mission in close medium long rectangle; do
  for s in $(seq 1 10); do
    fly "$mission" "$s" $(( s % 4 + 2 )) $(( 47 * s % 360 )) "0.$(( s % 9 + 1 ))" \
      "$out/train/$mission-$s" &
    (( ++n % 2 == 0 )) && wait
  done
  for s in 101 102 103; do
    fly "$mission" "$s" $(( s % 4 + 2 )) $(( 31 * s % 360 )) "0.$(( s % 9 + 1 ))" \
      "$out/held/$mission-$s" &
    (( ++n % 2 == 0 )) && wait
  done
  echo "$mission: done" >&2
done
wait
