#!/usr/bin/env bash
# Scaling figures of the release binary, printed as Markdown tables (BENCHMARKS.md):
#   benches/scaling.sh db      database build time against cells and threads, peak RSS
#   benches/scaling.sh batch   batch time against rows (1k, 10k, 100k) and per kind, peak RSS
#   benches/scaling.sh query   one query in a fresh process (median of 30), peak RSS
# Each figure is the median of RUNS runs (default 5; the 100k batch and the finest grids 3).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --bins --examples
bin=target/release/aerostat
work=target/scaling
mkdir -p "$work"
runs=${RUNS:-5}
# median wall seconds and max peak RSS (MB) of a command over N runs: "seconds rss"
measure() {
  local n=$1
  shift
  local times=() rss=0
  for _ in $(seq 1 "$n"); do
    local t0 t1 m
    t0=$(date +%s.%N)
    m=$( { /usr/bin/time -f "%M" "$@" > /dev/null 2> "$work/err"; } 2>&1; tail -n 1 "$work/err")
    t1=$(date +%s.%N)
    times+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}')")
    m=${m##*$'\n'}
    [ "$m" -gt "$rss" ] 2>/dev/null && rss=$m
  done
  local med
  med=$(printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
  printf '%.3f %.0f\n' "$med" "$(awk -v r="$rss" 'BEGIN {print r / 1024}')"
}
case "${1:-db}" in
db)
  echo "| D step [m] | lengths | cells | 1 thread [s] | 2 threads [s] | speed-up | µs per cell (2 threads) | peak RSS [MB] |"
  echo "|---|---|---|---|---|---|---|---|"
  for step in 0.04 0.02 0.01 0.005; do
    for n in 51 101 201; do
      diam=$(python3 -c "print(int((10 - 2.63) / $step + 1e-9) + 1)")
      cells=$((diam * n))
      r=$runs
      [ "$cells" -gt 150000 ] && r=3
      read -r t1 _ < <(measure "$r" "$bin" build --d-step-m "$step" --length-samples "$n" --threads 1 -o "$work/db.parquet")
      read -r t2 m2 < <(measure "$r" "$bin" build --d-step-m "$step" --length-samples "$n" --threads 2 -o "$work/db.parquet")
      printf '| %s | %s | %s | %s | %s | %.2f | %.1f | %s |\n' "$step" "$n" "$cells" "$t1" "$t2" \
        "$(awk -v a="$t1" -v b="$t2" 'BEGIN {print a / b}')" \
        "$(awk -v t="$t2" -v c="$cells" 'BEGIN {print t * 2e6 / c}')" "$m2"
    done
  done
  ;;
batch)
  db="$work/default.parquet"
  "$bin" build -o "$db" > /dev/null
  echo "| rows | wall [s] | ms per row | peak RSS [MB] |"
  echo "|---|---|---|---|"
  for rows in 1000 10000 100000; do
    target/release/examples/targets "$rows" 11 > "$work/targets-$rows.csv"
    r=$runs
    [ "$rows" -ge 100000 ] && r=3
    read -r t m < <(measure "$r" "$bin" batch "$work/targets-$rows.csv" --db "$db" -o "$work/results.csv")
    printf '| %s | %s | %.3f | %s |\n' "$rows" "$t" "$(awk -v t="$t" -v n="$rows" 'BEGIN {print t * 1000 / n}')" "$m"
  done
  echo
  echo "| kind (of the 10,000) | rows | wall [s] | ms per row (2 threads) |"
  echo "|---|---|---|---|"
  python3 - "$work/targets-10000.csv" "$work" <<'PY'
import sys
lines = open(sys.argv[1]).read().splitlines()
kinds = {"xh-real": [], "xh-random": [], "d-given": [], "l-given": []}
for k, line in enumerate(lines[1:]):
    c = line.split(",")
    kind = "xh-real" if k % 4 in (0, 1) else "xh-random" if k % 4 == 2 else ("d-given" if c[3] else "l-given")
    kinds[kind].append(line)
for kind, rows in kinds.items():
    open(f"{sys.argv[2]}/kind-{kind}.csv", "w").write("\n".join([lines[0]] + rows) + "\n")
PY
  for kind in xh-real xh-random d-given l-given; do
    rows=$(($(wc -l < "$work/kind-$kind.csv") - 1))
    read -r t _ < <(measure "$runs" "$bin" batch "$work/kind-$kind.csv" --db "$db" -o "$work/results.csv")
    printf '| %s | %s | %s | %.3f |\n' "$kind" "$rows" "$t" "$(awk -v t="$t" -v n="$rows" 'BEGIN {print t * 1000 / n}')"
  done
  ;;
query)
  db="$work/default.parquet"
  [ -f "$db" ] || "$bin" build -o "$db" > /dev/null
  # process start-up is a large part of a query: hyperfine (Debian's package) times it
  # without a wrapper process; without it, the wrapper's own cost is in the figure
  if command -v hyperfine > /dev/null; then
    hyperfine -N -w 3 -r 30 --export-json "$work/query.json" \
      "$bin query --x-m 4000 --h-m 4000 --db $db" > /dev/null 2>&1 || true
    t=$(python3 -c "import json; print(json.load(open('$work/query.json'))['results'][0]['median'])")
  else
    read -r t _ < <(measure 30 "$bin" query --x-m 4000 --h-m 4000 --db "$db")
  fi
  read -r _ m < <(measure 3 "$bin" query --x-m 4000 --h-m 4000 --db "$db")
  echo "| one query in a fresh process (X = H = 4000 m) | median $(awk -v t="$t" 'BEGIN {printf "%.1f", t * 1000}') ms | peak RSS $m MB |"
  ;;
esac
