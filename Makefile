# usf-repro: the two contract commands are `make figures` and `make test`.
#
# One cargo profile (release) is used for everything -- tests, stage binaries,
# benchmarks -- and one persistent target directory, shared with .ci/run, so
# nothing is compiled twice.

CARGO_TARGET_DIR ?= $(HOME)/.cache/usf-repro/target
export CARGO_TARGET_DIR
CARGO   ?= cargo
PROFILE ?= paper
BIN     := $(CARGO_TARGET_DIR)/release

.PHONY: all build figures test unit-tests check-figures update-figure-references \
        stress bench bench-error paper help

all: figures

help:
	@echo "make figures [PROFILE=paper|quick]   regenerate every figure of the paper"
	@echo "make test                            all tests (unit, snapshot, figure-diff)"
	@echo "make check-figures [PROFILE=...]      compare regenerated figures with references"
	@echo "make update-figure-references         deliberately rewrite the committed references"
	@echo "make stress                           long engine stress tests (not in CI)"
	@echo "make bench                            engine throughput benchmarks"

build:
	$(CARGO) build --release --workspace --bins

figures: build
	$(BIN)/predict --figures figures --profile $(PROFILE)
	$(BIN)/simulate --profile $(PROFILE)
	$(BIN)/reduce --profile $(PROFILE)
	$(BIN)/plot --profile $(PROFILE)

unit-tests:
	$(CARGO) test --release --workspace

test: unit-tests check-figures

check-figures:
	$(MAKE) figures PROFILE=quick
	$(BIN)/check-figures --profile $(PROFILE)

update-figure-references: build
	$(MAKE) figures PROFILE=quick
	$(BIN)/check-figures --update --profile quick

stress:
	$(CARGO) run --release -p sim --bin edmd-stress

bench:
	$(CARGO) run --release -p sim --bin edmd-bench
	$(CARGO) run --release -p sim --bin dsmc-bench
