# usf-repro: the two contract commands are `make figures` and `make test`.
#
# One cargo profile (release) is used for everything -- tests, stage binaries,
# benchmarks -- and one persistent target directory, shared with .ci/run, so
# nothing is compiled twice.
#
# Each statistics profile keeps its own data root, data/$(PROFILE)/:
#   runs/      cached trajectories (data/<profile>/runs/<run-key>/traj-*.parquet)
#   theory/    predict's tables      reduced/   reduce's tables
#   provenance/timings.tsv           wall time of every stage (scripts/timed)
# Figures go to figures/out/ (paper profile) or figures/out/<profile>/.

CARGO_TARGET_DIR ?= $(HOME)/.cache/usf-repro/target
export CARGO_TARGET_DIR
CARGO   ?= cargo
PROFILE ?= paper
BIN     := $(CARGO_TARGET_DIR)/release
DATA    := data/$(PROFILE)
ifeq ($(PROFILE),paper)
FIGOUT  := figures/out
else
FIGOUT  := figures/out/$(PROFILE)
endif
TIMED   := TIMINGS=$(DATA)/provenance/timings.tsv scripts/timed

.PHONY: all help build figures test unit-tests check-figures update-figure-references mutants \
        paper stress bench bench-error fmt-check clippy workflow-env workflow test-workflow test-slurm \
        browser-env paper-browser-check paper-pdf

all: figures

help:
	@echo "make figures [PROFILE=paper|quick]   regenerate every figure of the paper"
	@echo "make test                            all tests: unit, snapshot, and the quick figure-diff check"
	@echo "make check-figures [PROFILE=...]      rerun a profile and compare its figures with figures/reference"
	@echo "make update-figure-references [PROFILE=...]  deliberately rewrite the committed references"
	@echo "make paper [PROFILE=...]             render the reproduction report paper/build/index.html"
	@echo "make paper-browser-check [PROFILE=...]  the report in headless Chromium: checks and screenshots"
	@echo "make paper-pdf [PROFILE=...]         the report as paper/build/report.pdf, checked page by page"
	@echo "make workflow [PROFILE=...]          figures and report through Snakemake (workflow/Snakefile), local"
	@echo "make test-workflow                   the workflow against make figures PROFILE=quick (part of make test)"
	@echo "make test-slurm                      the quick profile through a real one-node Slurm on this machine"
	@echo "make stress                           long engine stress tests (not in CI)"
	@echo "make clippy                           the lint CI runs (warnings are errors)"
	@echo "make bench                            engine throughput benchmarks"
	@echo "make bench-error                      standard error against CPU time, both engines"
	@echo "make fmt-check                        the code is as cargo fmt leaves it (rustfmt.toml)"
	@echo "make mutants [MUTANTS_FLAGS=...]      mutation testing of the physics kernels (cargo-mutants; hours)"

# --all-targets builds the tests too, with the same feature set as `cargo test`,
# so `make figures` and `make test` share every compiled artifact.
build:
	$(CARGO) build --release --workspace --all-targets

figures: build
	$(TIMED) predict-$(PROFILE)  $(BIN)/predict --figures figures --out $(DATA)/theory
	$(TIMED) simulate-$(PROFILE) $(BIN)/simulate --profile $(PROFILE) --data $(DATA)
	$(TIMED) reduce-$(PROFILE)   $(BIN)/reduce --profile $(PROFILE) --data $(DATA) --out $(DATA)/reduced
	$(TIMED) plot-$(PROFILE)     $(BIN)/plot --profile $(PROFILE) --data $(DATA) --out $(FIGOUT)

unit-tests: build
	$(CARGO) test --release --workspace

test: unit-tests
	$(MAKE) check-figures PROFILE=quick
	$(MAKE) test-workflow

check-figures: figures
	$(BIN)/check-figures --profile $(PROFILE) --fresh $(FIGOUT)

update-figure-references: figures
	$(BIN)/check-figures --profile $(PROFILE) --fresh $(FIGOUT) --update

paper: build
	$(TIMED) paper-$(PROFILE) $(BIN)/paper --out paper/build/index.html --profile $(PROFILE) \
	    --data $(DATA) --figures-out $(FIGOUT)
	$(BIN)/paper --check paper/build/index.html --profile $(PROFILE) --data $(DATA) --figures-out $(FIGOUT)

# The report in a real browser: headless Chromium (Debian's chromium) and poppler-utils
# (pdftoppm, pdfinfo), installed with apt when missing (needs root).
browser-env:
	@if ! command -v chromium >/dev/null || ! command -v pdftoppm >/dev/null; then \
	    (apt-get update -q && apt-get install -y -q chromium poppler-utils) >/dev/null || \
	    { echo "browser-env: apt-get install chromium poppler-utils failed (needs root)" >&2; exit 1; }; fi

# images decoded, formulas with a box, no console error, no sideways scrolling at 1280 and 390 px,
# table-of-contents links resolve; full-page screenshots paper/build/screenshot-{desktop,phone}.png
paper-browser-check: paper browser-env
	$(BIN)/paper-browser check paper/build/index.html --out paper/build

paper-pdf: paper browser-env
	$(BIN)/paper-browser pdf paper/build/index.html paper/build/report.pdf
	$(BIN)/paper-browser pdf-check paper/build/report.pdf

# The workflow (workflow/Snakefile): Snakemake and its Slurm executor plugin in a project-local
# virtual environment, installed from the pinned workflow/requirements.txt.
VENV      := .venv
SNAKEMAKE := $(VENV)/bin/snakemake

workflow-env: $(SNAKEMAKE)

$(SNAKEMAKE): workflow/requirements.txt
	python3 -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --disable-pip-version-check -r workflow/requirements.txt
	touch $@

# make figures and make paper as a workflow, with the local executor on this machine's 2 cores
workflow: build workflow-env
	$(SNAKEMAKE) -s workflow/Snakefile --profile workflow/profiles/local --config profile=$(PROFILE)

# The workflow against make figures PROFILE=quick: kill and resume, byte-identical outputs
test-workflow: build workflow-env
	$(MAKE) figures PROFILE=quick
	SNAKEMAKE=$(SNAKEMAKE) scripts/test-workflow

# The quick profile through a real one-node Slurm (slurmctld, slurmd, slurmdbd on localhost;
# installs Debian's slurm-wlm, slurmdbd, munge, mariadb-server when missing; needs root)
test-slurm: build workflow-env
	$(MAKE) figures PROFILE=quick
	SNAKEMAKE=$(SNAKEMAKE) scripts/test-slurm

# the #[ignore]d tests of sim/tests/stress.rs; STRESS_SCALE=0.01 for a quick pass
stress:
	$(CARGO) test --release -p sim --test stress -- --ignored --nocapture --test-threads 1

bench:
	$(CARGO) run --release -p bench --bin edmd-bench
	$(CARGO) run --release -p bench --bin dsmc-bench

clippy:
	$(CARGO) clippy --release --workspace --all-targets -- -D warnings

# Mutation testing of the physics kernels (cargo-mutants, installed on first use under $(TOOLS);
# settings in .cargo/mutants.toml). All of them: about 3700 mutants, a day on 2 cores; narrow with
# MUTANTS_FILES=stats/src/pooled.rs and MUTANTS_FLAGS='-F collision_impulse'. Results in
# mutants.out/ (caught.txt, missed.txt, timeout.txt, unviable.txt).
TOOLS ?= $(HOME)/.cache/usf-repro/tools
MUTANTS_VERSION := 27.1.0
# CARGO_TARGET_DIR is unset: cargo-mutants then builds inside each of its copies of the tree (one
# per job of -j N), so mutated builds never replace the stage binaries or hold the main build's
# lock, and parallel jobs do not overwrite each other's test binaries (a job would otherwise test
# another job's mutant)
MUTANTS_FILES ?= theory/src/**/*.rs stats/src/**/*.rs sim/src/edmd/collision.rs sim/src/edmd/geometry.rs \
    sim/src/observables.rs sim/src/params.rs sim/src/dsmc/*.rs
mutants:
	@test -x $(TOOLS)/bin/cargo-mutants || $(CARGO) install --locked cargo-mutants --version $(MUTANTS_VERSION) --root $(TOOLS)
	PATH="$(TOOLS)/bin:$$PATH" env -u CARGO_TARGET_DIR \
	    $(CARGO) mutants $(foreach f,$(MUTANTS_FILES),-f '$(f)') $(MUTANTS_FLAGS)

# Skipped, not failed, where rustfmt is not installed (a toolchain without
# the component); CI runs it before the tests.
fmt-check:
	@if $(CARGO) fmt --version >/dev/null 2>&1; then $(CARGO) fmt --all --check && echo "fmt-check: ok"; \
	else echo "fmt-check: rustfmt is not installed (rustup component add rustfmt), skipped"; fi

# Standard error of B22(0), B33(0), <c^4> against CPU time for both engines
# (figures/out/bench_error.{csv,svg}, bench_error_summary.csv); about 3 minutes
# on 2 cores. BENCH_ERROR_FLAGS=--quick for a 15-second version.
bench-error: build
	$(BIN)/bench-error --out figures/out $(BENCH_ERROR_FLAGS)
