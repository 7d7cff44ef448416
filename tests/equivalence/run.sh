#!/usr/bin/env bash
# Behaviour-equivalence check: runs the release binary on fixed inputs and compares a checksum
# of every output with tests/equivalence/reference.sha256. `make equivalence` runs it; `make
# equivalence-record` rewrites the reference (after a change of output that is intended).
#
#   tests/equivalence/run.sh [check|record|outputs]
#
# `outputs` only writes the outputs, for tests/equivalence/compare.py, which compares two runs
# by value (for changes meant to move numbers within their tolerances). AEROSTAT_BIN (default
# target/release/aerostat) and EQUIVALENCE_OUT (default target/equivalence) pick another
# binary, e.g. one built from an older commit, and another output folder.
#
# Outputs: the default database's rows and metadata (without the build time), the paper and
# example batches, a 10,000-target batch (examples/targets, seed 11) in CSV and Parquet,
# `ascent --json`, `profile --json`, `verify --json`, single queries and every figure.
set -euo pipefail
# a batch exits 1 when some rows have only a nearest answer: that is an answer here
answered() { "$@" || [ $? -eq 1 ]; }
cd "$(dirname "$0")/../.."
mode=${1:-check}
out=${EQUIVALENCE_OUT:-target/equivalence}
bin=${AEROSTAT_BIN:-target/release/aerostat}
rm -rf "$out"
mkdir -p "$out"
cargo build --release --quiet --bins --examples
db="$out/design.parquet"
"$bin" build --out "$db" > /dev/null
# the database's rows, every column, and its metadata less the build time, as text
python3 - "$db" > "$out/design-rows.csv" <<'PY'
import sys, pyarrow.parquet as pq
t = pq.read_table(sys.argv[1])
meta = {k.decode(): v.decode() for k, v in pq.ParquetFile(sys.argv[1]).metadata.metadata.items()}
meta.pop("aerostat.build_seconds", None)
for k in sorted(meta):
    print(f"# {k} = {meta[k]}")
cols = t.column_names
print(",".join(cols))
data = [t.column(c).to_pylist() for c in cols]
for row in zip(*data):
    print(",".join("" if v is None else repr(v) for v in row))
PY
answered "$bin" batch queries/paper.csv --db "$db" -o "$out/paper.csv" > /dev/null
answered "$bin" batch queries/example.csv --db "$db" -o "$out/example.csv" > /dev/null
target/release/examples/targets 10000 11 > "$out/targets-10k.csv"
answered "$bin" batch "$out/targets-10k.csv" --db "$db" -o "$out/targets-10k-results.csv" > /dev/null
answered "$bin" batch queries/paper.csv --db "$db" -o "$out/paper.parquet" > /dev/null
answered "$bin" batch queries/paper.csv --db "$db" --json > "$out/paper.json"
"$bin" ascent --json > "$out/ascent.json"
"$bin" ascent --method segments --json > "$out/ascent-segments.json"
"$bin" profile --length-m 1000 --json > "$out/profile.json"
"$bin" verify --length-m 1000 --json > "$out/verify.json"
for q in "--x-m 4000 --h-m 4000" "--x-m 2000 --h-m 1500" "--l-m 267 --x-m 150" "--d-m 8 --h-m 4000" \
         "--d-m 6 --l-m 2000" "--d-m 5 --x-m 800 --max-stress-pa 2e7" "--x-m 3000 --h-m 2500 --max-stress-pa 3e7"; do
  name=$(echo "$q" | tr -c 'a-z0-9' '_')
  "$bin" query $q --db "$db" --json > "$out/query$name.json" || true
done
"$bin" plot ascent -o "$out/ascent.png"
"$bin" plot ascent -o "$out/ascent.svg"
"$bin" plot map --db "$db" -o "$out/map.png"
"$bin" plot query --x-m 4000 --h-m 4000 --db "$db" -o "$out/query.png"
"$bin" plot query --x-m 2000 --h-m 1500 --db "$db" -o "$out/query-nearest.svg" || true
"$bin" plot verify --length-m 1000 -o "$out/verify.png"
rm "$db"
(cd "$out" && sha256sum -- * | LC_ALL=C sort -k2) > "$out/../equivalence.sha256" && mv "$out/../equivalence.sha256" "$out/sha256"
if [ "$mode" = outputs ]; then
  echo "equivalence: $(wc -l < "$out/sha256") outputs in $out"
elif [ "$mode" = record ]; then
  cp "$out/sha256" tests/equivalence/reference.sha256
  echo "equivalence: reference recorded ($(wc -l < "$out/sha256") outputs)"
elif diff -u tests/equivalence/reference.sha256 "$out/sha256"; then
  echo "equivalence: $(wc -l < "$out/sha256") outputs identical to the reference"
else
  echo "equivalence: outputs differ from the reference (files in $out)" >&2
  exit 1
fi
