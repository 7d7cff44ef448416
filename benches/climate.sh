#!/usr/bin/env bash
# A site's climate at scale (issue 27), in one run: `aerostat climate` for one design on
# 1,000 and 7,300 soundings (a decade of twice-daily ascents) of one fictional IGRA 2 station
# (tests/fixtures/climate/make.py: one shape scaled and turned per sounding), and the
# availability design (95 %) on the 1,000. Prints wall times (best of 3 for climate), the time
# per profile, and the peak memory of each climate run (bounded: the profiles are streamed).
#
#   benches/climate.sh      (make bench-climate)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=target/release/aerostat
cargo build --release --quiet --bin aerostat
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
mkdir -p "$out/1k" "$out/7k"
python3 tests/fixtures/climate/make.py 1000 "$out/1k"
python3 tests/fixtures/climate/make.py 7300 "$out/7k"
req=(--min-altitude-m 1000 --max-stress-pa 200e6)
secs() { local t0 t1; t0=$(date +%s.%N); "$@" > "$out/last.txt" 2>&1; t1=$(date +%s.%N); echo "$t1 - $t0" | bc; }
best() { local b=1000000 t; for _ in 1 2 3; do t=$(secs "$@"); b=$(echo "if ($t < $b) $t else $b" | bc); done; echo "$b"; }
rss() { /usr/bin/time -f '%M' "$@" 2>&1 >/dev/null | tail -1; }
echo "threads: $(nproc)"
printf '%-44s %10s %14s %12s\n' run "seconds" "ms/profile" "peak MiB"
for n in 1k 7k; do
  count=$([ $n = 1k ] && echo 1000 || echo 7300)
  t=$(best "$bin" climate --d-m 6 --l-m 1500 --profiles "$out/$n/igra2-station.txt" "${req[@]}" -o "$out/rows.parquet")
  m=$(rss "$bin" climate --d-m 6 --l-m 1500 --profiles "$out/$n/igra2-station.txt" "${req[@]}" -o "$out/rows.parquet")
  printf '%-44s %10.3f %14.3f %12.1f\n' "climate, $count profiles (target ≤ 2 s at 1,000)" "$t" "$(echo "1000 * $t / $count" | bc -l)" "$(echo "$m / 1024" | bc -l)"
done
t=$(secs "$bin" design --profiles "$out/1k/igra2-station.txt" --availability 0.95 "${req[@]}")
printf '%-44s %10.3f\n' "design --availability 0.95, 1,000 profiles (≤ 60 s)" "$t"
sed -n 2p "$out/last.txt"
