#!/usr/bin/env bash
# The readers' cost (issues 39, 40): a site's profiles read to their end and decoded, with
# nothing solved (`plot windrose` reads every profile and draws one small figure), and a query
# in a fresh process (the design database read): an ERA5-like long table of 7,300 profiles ×
# 37 levels in Parquet (zstd, pandas) and CSV, an IGRA 2 file of 7,300 soundings whose levels
# all carry heights (tests/fixtures/climate/make.py), one of 7,300 soundings as NOAA's raw
# files carry them (tests/fixtures/igra2: 25 levels, 15 of them wind levels without a height,
# computed from pressure; each surface given a height so the old reader reads them too), the
# default database. With OLD_BIN set, each run alternates the two binaries (interleaved,
# medians of RUNS); the per-profile column is the new binary's time over 7,300.
#
#   benches/readers.sh                       (make bench-readers)
#   OLD_BIN=/path/to/old/aerostat benches/readers.sh
set -euo pipefail
cd "$(dirname "$0")/.."
new=${NEW_BIN:-target/release/aerostat}
old=${OLD_BIN:-}
runs=${RUNS:-9}
[ -n "${NEW_BIN:-}" ] || cargo build --release --quiet --bin aerostat
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
python3 - "$out" <<'PY'
import sys, numpy as np, pandas as pd
out = sys.argv[1]
rng = np.random.default_rng(1)
P, L = 7300, 37
h = np.tile(np.linspace(0, 11000, L), P) + rng.normal(0, 30, P * L)
df = pd.DataFrame({
    "profile_id": np.repeat(np.arange(P), L).astype(str),
    "height_m": h.round(1),
    "speed_m_per_s": np.abs(rng.normal(8, 4, P * L)).round(2),
    "direction_deg": rng.uniform(0, 360, P * L).round(1),
    "time": (pd.Timestamp("2000-01-01") + pd.to_timedelta(np.repeat(np.arange(P) * 12, L), unit="h")).strftime("%Y-%m-%dT%H:%M"),
})
df.to_parquet(f"{out}/long.parquet", compression="zstd")
df.to_csv(f"{out}/long.csv", index=False)
PY
mkdir -p "$out/igra"
python3 tests/fixtures/climate/make.py 7300 "$out/igra" > /dev/null
igra=$(ls "$out"/igra/*.txt | head -1)
# the raw-format fixture's 4 soundings, 1,825 times on successive days, each surface at 200 m
python3 - "$out/raw.txt" <<'PY'
import datetime, sys
text = open("tests/fixtures/igra2/ZZM00099998-data.txt").read().splitlines()
soundings, cur = [], None
for line in text:
    if line.startswith("#"):
        cur = [line]
        soundings.append(cur)
    else:
        if line.startswith("21") and line[16:21] == "-9999":
            line = line[:16] + "  200" + line[21:]
        cur.append(line)
day = datetime.date(2000, 1, 1)
with open(sys.argv[1], "w") as f:
    for k in range(1825):
        for s in soundings:
            d = day + datetime.timedelta(days=k)
            h = s[0]
            f.write(h[:13] + f"{d.year:04} {d.month:02} {d.day:02}" + h[23:] + "\n")
            f.write("\n".join(s[1:]) + "\n")
PY
db=data/design.parquet
[ -e "$db" ] || "$new" build --out "$db" > /dev/null
secs() { local t0 t1; t0=$(date +%s.%N); "$@" > /dev/null 2>&1 || { echo "failed: $*" >&2; exit 1; }; t1=$(date +%s.%N); echo "$t1 - $t0" | bc; }
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
printf '%-34s %10s %10s %7s %14s\n' "read" "new ms" "old ms" "ratio" "new µs/profile"
for what in long.parquet long.csv igra raw query; do
  : > "$out/n.txt"; : > "$out/o.txt"
  for _ in $(seq "$runs"); do
    for b in new old; do
      bin=$new; [ "$b" = old ] && bin=$old
      [ -n "$bin" ] || continue
      case "$what" in
        query) t=$(secs "$bin" query --x-m 4000 --h-m 4000 --db "$db") ;;
        igra) t=$(secs "$bin" plot windrose --profiles "$igra" --out "$out/rose.svg") ;;
        raw) t=$(secs "$bin" plot windrose --profiles "$out/raw.txt" --out "$out/rose.svg") ;;
        *) t=$(secs "$bin" plot windrose --profiles "$out/$what" --out "$out/rose.svg") ;;
      esac
      echo "$t" >> "$out/${b:0:1}.txt"
    done
  done
  n=$(median < "$out/n.txt")
  if [ -n "$old" ]; then
    o=$(median < "$out/o.txt")
    per=$([ "$what" = query ] && echo "" || echo "$n * 1000000 / 7300" | bc -l)
    printf '%-34s %10.1f %10.1f %7.2f %14s\n' "$what" "$(echo "$n * 1000" | bc)" "$(echo "$o * 1000" | bc)" "$(echo "$n / $o" | bc -l)" "${per:+$(printf '%.1f' "$per")}"
  else
    printf '%-34s %10.1f\n' "$what" "$(echo "$n * 1000" | bc)"
  fi
done
