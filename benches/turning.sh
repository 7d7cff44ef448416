#!/usr/bin/env bash
# The tether in three dimensions against the planar model on the same speeds, in one run
# (issue 26): the default database build and `ascent` (D = 5 and 8 m, 20 runs each) on each
# sounding in DIR (default ../shared/data/soundings, read in place, never copied) and on the
# test fixture tests/fixtures/wind-turning.csv, each against the same levels without their
# directions (planar), and the power law with a veer of 30°/km against none. Prints the
# times, the 3-D / planar ratios and the failed rows of each build.
#
#   benches/turning.sh [DIR]      (make bench-turning)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-../shared/data/soundings}
bin=target/release/aerostat
cargo build --release --quiet --bin aerostat
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
secs() { local t0 t1; t0=$(date +%s.%N); "$@" > "$out/last.txt" 2>&1 || true; t1=$(date +%s.%N); echo "$t1 - $t0" | bc; }
ascents() { local t0 t1; t0=$(date +%s.%N); for _ in $(seq 20); do for d in 5 8; do "$bin" ascent --diameter-m $d "$@" > /dev/null 2>&1 || true; done; done; t1=$(date +%s.%N); echo "($t1 - $t0) / 20" | bc -l; }
# the same levels as a speed-only CSV at the same ground altitude: the planar counterpart
planar() {
  "$bin" profile --length-m 10 --wind-profile "$1" --json | python3 -c '
import json, sys
s = json.load(sys.stdin)["summary"]["wind_profile"]
print("height_m,speed_m_per_s")
for h, v in zip(s["heights_m"], s["speeds_m_per_s"]): print(f"{h!r},{v!r}")' > "$2"
  "$bin" config --wind-profile "$1" | sed -n 's/^ground_altitude_m = \(.*\)/\1/p' | head -1
}
printf '%-28s %9s %7s %9s %7s %7s %10s %10s %7s\n' wind "3-D build" failed "plan. s" failed ratio "3-D asc s" "plan. s" ratio
row() {
  local name=$1; shift
  local n=$(( $# / 2 )); local three=("${@:1:$n}") flat=("${@:$((n + 1))}")
  b3=$(secs "$bin" build "${three[@]}" --out "$out/a.parquet"); f3=$(grep -o '[0-9]* failed' "$out/last.txt" | cut -d' ' -f1)
  b2=$(secs "$bin" build "${flat[@]}" --out "$out/b.parquet"); f2=$(grep -o '[0-9]* failed' "$out/last.txt" | cut -d' ' -f1)
  a3=$(ascents "${three[@]}"); a2=$(ascents "${flat[@]}")
  printf '%-28s %9.2f %7s %9.2f %7s %7.2f %10.4f %10.4f %7.2f\n' "$name" "$b3" "$f3" "$b2" "$f2" "$(echo "$b3 / $b2" | bc -l)" "$a3" "$a2" "$(echo "$a3 / $a2" | bc -l)"
}
for f in "$dir"/* tests/fixtures/wind-turning.csv; do
  case "$f" in *.md) continue ;; esac
  g=$(planar "$f" "$out/flat.csv")
  row "$(basename "$f")" --wind-profile "$f" --ground-altitude-m "${g:-0}" --wind-profile "$out/flat.csv" --ground-altitude-m "${g:-0}"
done
row "power law, veer 30°/km" --veer-deg-per-km 30 --veer-deg-per-km 0
