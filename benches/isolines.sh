#!/usr/bin/env bash
# Isolines on the model (issue 29): `plot map` (png, svg), `plot query`, `plot design` and
# `GET /api/map` (the first request, then 10 with other targets), for two binaries in one run
# (default: the one before the isolines were drawn on the model, OLD, and this build).
#
#   benches/isolines.sh OLD_BINARY [NEW_BINARY]
set -euo pipefail
old=${1:?give the binary to compare with}
new=${2:-$(cd "$(dirname "$0")/.." && pwd)/target/release/aerostat}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$new" build -o design.parquet > /dev/null
avg() { local t0 t1; t0=$(date +%s.%N); for k in $(seq $1); do "${@:2}" > /dev/null 2>&1; done; t1=$(date +%s.%N); echo "($t1 - $t0) / $1" | bc -l; }
for b in old new; do
  if [ $b = old ]; then bin=$old; else bin=$new; fi
  png=$(avg 10 $bin plot map --db design.parquet -o m.png)
  svg=$(avg 10 $bin plot map --db design.parquet -o m.svg)
  q=$(avg 10 $bin plot query --x-m 4000 --h-m 4000 --db design.parquet -o q.png)
  $bin design --wind-m-per-s 2:5 --min-altitude-m 2000 --max-drift-m 3000 >/dev/null 2>&1
  d=$(avg 3 $bin plot design --wind-m-per-s 2:5 --min-altitude-m 2000 --max-drift-m 3000 -o d.png)
  # the first request of 5 fresh servers (the labelled lines are drawn), then 10 more of one
  first=0
  for run in 1 2 3 4 5; do
    $bin serve --port 0 --db design.parquet > serve.out 2>/dev/null &
    pid=$!; sleep 1
    url=$(grep -o 'http://[0-9.:]*/' serve.out)
    t=$(curl -s -o /dev/null -w "%{time_total}" "${url}api/map?x_m=4000&h_m=4000")
    first=$(echo "$first + $t / 5" | bc -l)
    if [ $run -lt 5 ]; then kill $pid; wait $pid 2>/dev/null || true; fi
  done
  rest=0; for k in $(seq 10); do t=$(curl -s -o /dev/null -w "%{time_total}" "${url}api/map?x_m=$((3000+k*50))&h_m=4000"); rest=$(echo "$rest + $t/10" | bc -l); done
  kill $pid; wait $pid 2>/dev/null || true
  printf '%-4s plot map png %.3f s  svg %.3f s  plot query %.3f s  plot design %.3f s  /api/map first %.3f s (mean of 5 servers), next 10 (other targets) %.3f s each\n' $b $png $svg $q $d $first $rest
done
