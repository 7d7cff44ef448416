# Thin wrappers over cargo and the binary. `make` = `make check` = what CI runs.
CARGO ?= cargo

.PHONY: docs test-browser screenshots bench-serve check msrv check-polars lint-polars test-polars check-python lint-python test-python python python-example sql-examples fmt fmt-check lint test test-unit test-cli fuzz proptest-long build ascent db queries figures bench bench-batch convergence fem-convergence doc equivalence equivalence-record bench-db bench-query bench-soundings bench-turning bench-climate bench-body bench-readers clean

check: fmt-check lint msrv test

fmt:
	$(CARGO) fmt

fmt-check:
	$(CARGO) fmt --check

lint:
	$(CARGO) clippy --all-targets -- -D warnings

test:
	$(CARGO) test

# The documents written from the parameter table (src/config/parameters.rs): README's table,
# Python's docstring and Design type (tests/parameters.rs checks them; this writes them).
docs:
	AEROSTAT_BLESS=1 $(CARGO) test --test parameters

# The Rust the README states: each package's rust-version is the highest its dependency tree
# declares (tests/toolchain/check.py); clippy's incompatible_msrv lint (make lint) holds our
# own code to it.
msrv:
	python3 tests/toolchain/check.py

# The opt-in `polars` feature (`aerostat sql`): clippy and the whole test suite with it (CI runs
# both this and `make check`).
check-polars: lint-polars test-polars

lint-polars:
	$(CARGO) clippy --features polars --all-targets -- -D warnings

test-polars:
	$(CARGO) test --features polars

# The Python package (python/: PyO3, built by maturin as `pip install ./python` does; release
# profile, so it shares the release build of `make equivalence`): clippy on its Rust, its unit
# tests, and pytest against the CLI (CI runs this after `make equivalence`).
check-python: lint-python test-python

lint-python:
	$(CARGO) clippy -p aerostat-python --all-targets -- -D warnings

python:
	python3 -m pip install --quiet --disable-pip-version-check "./python[test]"

test-python: python
	$(CARGO) test --release -p aerostat-python
	python3 -m pytest -q python/tests

# The README's "From Python" example (needs matplotlib), run from the project root.
python-example: python queries
	python3 python/examples/notebook.py

# The page of `aerostat serve` in headless Chromium (Debian's chromium and chromium-driver,
# driven by Selenium from PyPI): what it shows against the CLI's answers (release build).
test-browser:
	$(CARGO) build --release --bin aerostat
	python3 -m pytest -q tests/browser

# The README's screenshots of the page (docs/serve-*.png), taken by the browser tests.
screenshots:
	$(CARGO) build --release --bin aerostat
	AEROSTAT_SCREENSHOTS=docs python3 -m pytest -q tests/browser -k "inverse_design or readable"

test-unit:
	$(CARGO) test --lib

test-cli:
	$(CARGO) test --test cli

# Mutated input to every reader, 10,000 cases each (CI runs 300): counts and times printed.
fuzz:
	AEROSTAT_FUZZ_CASES=10000 $(CARGO) test --release --test fuzz -- --nocapture --test-threads 1

proptest-long:
	PROPTEST_CASES=2000 $(CARGO) test --release --test invariants

build:
	$(CARGO) build --release

# The main job on the built-in defaults (the paper's Table 1 balloon).
ascent:
	$(CARGO) run --release -- ascent --out data/ascent.csv

# The default design database (D 2.63–10 m × 101 lengths) and the shipped target lists.
db:
	$(CARGO) run --release -- build --out data/design.parquet

queries: db
	$(CARGO) run --release -- batch queries/paper.csv -o data/paper-results.csv || [ $$? -eq 1 ]
	$(CARGO) run --release -- batch queries/example.csv -o data/example-results.csv || [ $$? -eq 1 ]

# The README's "Explore the design table" queries (queries/sql/), release build with polars; the
# wind-axis database they read is built once.
SQL = $(CARGO) run --release --features polars -- sql
sql-examples: queries
	test -e data/wind.parquet || $(CARGO) run --release -- build --wind-m-per-s 2:5 -o data/wind.parquet
	$(SQL) --file queries/sql/stress-altitude.sql
	$(SQL) --file queries/sql/worst-wind.sql --db data/wind.parquet
	$(SQL) --file queries/sql/results-targets.sql --table results=data/example-results.csv --table targets=queries/example.csv

# The Table 1 figures in docs/ (README).
figures: db
	$(CARGO) run --release -- plot ascent -o docs/ascent.png
	$(CARGO) run --release -- plot map -o docs/map.png
	$(CARGO) run --release -- plot query --x-m 4000 --h-m 4000 -o docs/query.png
	-$(CARGO) run --release -- plot query --x-m 2000 --h-m 1500 -o docs/query-nearest.png
	$(CARGO) run --release -- plot verify --length-m 1000 -o docs/verify.png
	$(CARGO) run --release -- plot envelope --d-m 8.4164 --l-m 6027.86 --wind-m-per-s 1:8 -o docs/envelope.png
	$(CARGO) run --release -- plot design --wind-m-per-s 2:4 --min-altitude-m 3000 --max-drift-m 4500 --max-stress-pa 90e6 -o docs/design.png

bench:
	$(CARGO) bench --bench forward

# Scaling tables (BENCHMARKS.md): database build time against cells and threads; batch time
# against rows (1k, 10k, 100k of examples/targets, seed 11) and per kind of target; one query
# in a fresh process; each with its peak RSS.
# API latency of `aerostat serve` (200 calls per endpoint) and the page's change-to-redraw time
# in headless Chromium (BENCHMARKS.md "aerostat serve").
bench-serve: db
	$(CARGO) build --release --bin aerostat
	python3 benches/serve.py

bench-db:
	bash benches/scaling.sh db

bench-batch:
	bash benches/scaling.sh batch

bench-soundings:
	bash benches/soundings.sh

bench-turning:
	bash benches/turning.sh

bench-climate:
	bash benches/climate.sh

bench-body:
	bash benches/body.sh

bench-readers:
	bash benches/readers.sh

bench-query:
	bash benches/scaling.sh query

convergence:
	$(CARGO) run --release --example convergence

fem-convergence:
	$(CARGO) run --release --example fem_convergence

# Behaviour check for refactors: every output of a fixed set of runs (database rows, batches,
# JSON reports, figures) compared by checksum with tests/equivalence/reference.sha256.
equivalence:
	bash tests/equivalence/run.sh

equivalence-record:
	bash tests/equivalence/run.sh record

doc:
	$(CARGO) doc --no-deps

clean:
	$(CARGO) clean
