# Thin wrappers over cargo and the binary. `make` = `make check` = what CI runs.
CARGO ?= cargo

.PHONY: check fmt fmt-check lint test test-unit test-cli proptest-long build ascent bench convergence fem-convergence doc clean

check: fmt-check lint test

fmt:
	$(CARGO) fmt

fmt-check:
	$(CARGO) fmt --check

lint:
	$(CARGO) clippy --all-targets -- -D warnings

test:
	$(CARGO) test

test-unit:
	$(CARGO) test --lib

test-cli:
	$(CARGO) test --test cli

proptest-long:
	PROPTEST_CASES=2000 $(CARGO) test --release --test invariants

build:
	$(CARGO) build --release

# The main job on the built-in defaults (the paper's Table 1 balloon).
ascent:
	$(CARGO) run --release -- ascent --out data/ascent.csv

bench:
	$(CARGO) bench --bench forward

convergence:
	$(CARGO) run --release --example convergence

fem-convergence:
	$(CARGO) run --release --example fem_convergence

doc:
	$(CARGO) doc --no-deps

clean:
	$(CARGO) clean
