#!/usr/bin/env bash
# Lifting bodies against the sphere in one run (issue 28): the default database build and 20
# ascents (D = 5 and 8 m) of the built-in sphere, the sphere written as a table
# (queries/bodies/sphere.csv), the illustrative kite-balloon table alone and with its harness
# (queries/bodies/kite-balloon.toml), at the default wind and at 8 m/s. Prints the times and
# the ratios to the sphere.
#
#   benches/body.sh      (make bench-body)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=target/release/aerostat
cargo build --release --quiet --bin aerostat
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
secs() { local t0 t1; t0=$(date +%s.%N); "$@" > "$out/last.txt" 2>&1 || true; t1=$(date +%s.%N); echo "$t1 - $t0" | bc; }
ascents() { local t0 t1; t0=$(date +%s.%N); for _ in $(seq 20); do for d in 5 8; do "$bin" ascent --diameter-m $d "$@" > /dev/null 2>&1 || true; done; done; t1=$(date +%s.%N); echo "($t1 - $t0) / 20" | bc -l; }
for wind in 3 8; do
  echo "reference wind $wind m/s"
  printf '  %-26s %9s %7s %7s %10s %7s\n' body "build s" failed ratio "ascent s" ratio
  base_b=""; base_a=""
  for body in sphere "sphere table" kite "kite with harness"; do
    case "$body" in
      sphere) flags=() ;;
      "sphere table") flags=(--body queries/bodies/sphere.csv) ;;
      kite) flags=(--body queries/bodies/kite-balloon-illustrative.csv) ;;
      *) flags=(--config queries/bodies/kite-balloon.toml) ;;
    esac
    b=$(secs "$bin" build "${flags[@]}" --wind-speed-m-per-s "$wind" --out "$out/db.parquet")
    f=$(grep -o '[0-9]* failed' "$out/last.txt" | cut -d' ' -f1)
    a=$(ascents "${flags[@]}" --wind-speed-m-per-s "$wind")
    base_b=${base_b:-$b}; base_a=${base_a:-$a}
    printf '  %-26s %9.2f %7s %7.2f %10.4f %7.2f\n' "$body" "$b" "$f" "$(echo "$b / $base_b" | bc -l)" "$a" "$(echo "$a / $base_a" | bc -l)"
  done
done
