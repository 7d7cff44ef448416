#!/usr/bin/env bash
# Measured winds against the power law, in one run (issue 24): the default database build,
# `ascent` at D = 5 and 8 m, and `design --wind-m-per-s 2:5`, each on the power law and on
# every sounding in DIR (default ../shared/data/soundings, read in place, never copied), with
# the ratio to the power law's time and the failed rows of each build.
#
#   benches/soundings.sh [DIR]      (make bench-soundings)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-../shared/data/soundings}
bin=target/release/aerostat
cargo build --release --quiet --bin aerostat
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
secs() { local t0 t1; t0=$(date +%s.%N); "$@" > "$out/last.txt" 2>&1 || true; t1=$(date +%s.%N); echo "$t1 - $t0" | bc; }
files=()
for f in "$dir"/*; do
  case "$f" in *.md) continue ;; esac
  files+=("$f")
done
printf '%-28s %10s %7s %8s %10s %10s %10s %6s\n' profile "build s" failed ratio "ascent s" ratio "design s" ratio
for what in power "${files[@]}"; do
  if [ "$what" = power ]; then wind=(); name="power law"; else wind=(--wind-profile "$what"); name=$(basename "$what"); fi
  b=$(secs "$bin" build "${wind[@]}" --out "$out/db.parquet")
  failed=$(grep -o '[0-9]* failed' "$out/last.txt" | cut -d' ' -f1)
  a=0
  for d in 5 8; do a=$(echo "$a + $(secs "$bin" ascent --diameter-m $d "${wind[@]}")" | bc); done
  g=$(secs "$bin" design --wind-m-per-s 2:5 --min-altitude-m 300 "${wind[@]}")
  if [ "$what" = power ]; then pb=$b; pa=$a; pg=$g; fi
  printf '%-28s %10.2f %7s %8.2f %10.3f %10.2f %10.2f %6.2f\n' "$name" "$b" "$failed" "$(echo "$b / $pb" | bc -l)" "$a" "$(echo "$a / $pa" | bc -l)" "$g" "$(echo "$g / $pg" | bc -l)"
done
