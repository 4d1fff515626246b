# libscc: the README's two commands are `make demo` and `make test`.
# Everything a fresh machine lacks (cbindgen, a Python venv with pinned fmpy) is installed here.

CARGO      ?= cargo
PYTHON     ?= python3
CC         ?= cc
TOOLS      := $(CURDIR)/.tools
CBINDGEN   := $(TOOLS)/bin/cbindgen
CBINDGEN_VERSION := 0.29.4
VENV       := $(CURDIR)/.venv
VPY        := $(VENV)/bin/python
RELEASE    := target/release
LIB        := $(RELEASE)/libscc.so
SCC        := $(RELEASE)/scc
CTESTS     := $(patsubst tests/c/%.c,target/c/%,$(wildcard tests/c/test_*.c))

export SCC_LIB := $(CURDIR)/$(LIB)
export SCC_CBINDGEN := $(CBINDGEN)

.PHONY: all build header demo test test-rust test-c test-c-sanitize test-python test-importer lint fmu \
	bench clean \
	validate-fmu validate-slump memcheck-python libclang bare-clone venv sweep-demo

all: build

build:
	$(CARGO) build --release

$(CBINDGEN):
	$(CARGO) install cbindgen --version $(CBINDGEN_VERSION) --locked --root $(TOOLS)

## The venv: fmpy, pytest, hypothesis (tests/python/requirements.txt), Dask and matplotlib for
## scc_sweep (python/requirements.txt), all pinned; python/ goes on its path (scc_sweep.pth).
$(VENV)/.installed: tests/python/requirements.txt python/requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt \
		-r python/requirements.txt
	echo "$(CURDIR)/python" > "$$($(VPY) -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/scc_sweep.pth"
	touch $@

venv: $(VENV)/.installed

## scc_sweep (docs/SWEEPS.md) on a LocalCluster: a 16-run grid of the 2D slice at 25 mm, then
## its workability map, target/sweep-demo/map.png (about a minute on 2 cores).
SWEEP_DEMO_OUT ?= target/sweep-demo
sweep-demo: fmu $(VENV)/.installed
	$(VPY) -m scc_sweep lbox --yield-stress 10:200:4 --viscosity 5:120:4 --dimension 2 --spacing 0.025 \
		--interval 0.1 --out $(SWEEP_DEMO_OUT)
	$(VPY) -m scc_sweep plot $(SWEEP_DEMO_OUT)

## Regenerate the committed C header from the Rust sources.
header: $(CBINDGEN)
	$(CBINDGEN) --quiet --output include/scc.h

## The main job: the default mix design, then the L-box of mix 60C through the FMU with fmpy,
## printed beside the measured and the thesis's simulated values (tools/lbox_demo.py).
demo: fmu $(VENV)/.installed
	$(SCC) mix design --strength 70MPa --viscosity 11
	$(VPY) tools/lbox_demo.py

test: lint test-rust test-c test-c-sanitize test-python test-importer
	@echo "make test: all suites passed"

lint:
	$(CARGO) fmt --check
	$(CARGO) clippy --release --all-targets -- -D warnings

test-rust:
	$(CARGO) test --release

target/c/%: tests/c/%.c tests/c/check.h include/scc.h build
	mkdir -p target/c
	$(CC) -std=c11 -Wall -Wextra -Werror -pedantic -Iinclude -DSCC_DATA_DIR='"$(CURDIR)/data"' $< \
		-L$(RELEASE) -lscc -lm -Wl,-rpath,$(CURDIR)/$(RELEASE) -o $@

## The C program against include/scc.h, under valgrind memcheck where available.
test-c: $(CTESTS)
	@for t in $(CTESTS); do \
		if command -v valgrind >/dev/null 2>&1; then \
			valgrind --quiet --error-exitcode=99 --leak-check=full --show-leak-kinds=definite --errors-for-leak-kinds=definite $$t || exit 1; \
		else \
			$$t || exit 1; \
		fi; \
	done

## The same C programs built with AddressSanitizer and UndefinedBehaviorSanitizer (only the C
## side is instrumented: libscc is Rust and links uninstrumented, which ASan allows), run so that
## any report fails: halt on the first error, leaks detected (LeakSanitizer works here; it is
## switched off only if SCC_SANITIZE_LEAKS=0). Skips with one line where $(CC) cannot build and
## run a sanitized program.
SAN_FLAGS  := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g
SAN_DIR    := target/c-sanitize
SCC_SANITIZE_LEAKS ?= 1
SAN_ENV    := ASAN_OPTIONS=halt_on_error=1:detect_leaks=$(SCC_SANITIZE_LEAKS):exitcode=98 \
	UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=97
test-c-sanitize: build
	@mkdir -p $(SAN_DIR)
	@if ! printf 'int main(void) { return 0; }\n' | \
		$(CC) $(SAN_FLAGS) -x c - -o $(SAN_DIR)/probe >/dev/null 2>&1 || ! $(SAN_ENV) $(SAN_DIR)/probe; then \
		echo "test-c-sanitize: skipped: $(CC) cannot build and run a program with $(SAN_FLAGS)"; \
		exit 0; \
	fi; \
	for src in tests/c/test_*.c; do \
		t=$(SAN_DIR)/$$(basename $$src .c); \
		$(CC) -std=c11 -Wall -Wextra -Werror -pedantic $(SAN_FLAGS) -Iinclude \
			-DSCC_DATA_DIR='"$(CURDIR)/data"' $$src -L$(RELEASE) -lscc -lm \
			-Wl,-rpath,$(CURDIR)/$(RELEASE) -o $$t || exit 1; \
		echo "$$t"; \
		$(SAN_ENV) $$t || { echo "test-c-sanitize: $$t failed under the sanitizers" >&2; exit 1; }; \
	done; \
	echo "test-c-sanitize: every C test clean under ASan and UBSan (leaks: $(SCC_SANITIZE_LEAKS))"

test-python: fmu $(VENV)/.installed $(CBINDGEN)
	$(VPY) -m pytest -q tests/python

## The two FMU archives (FMI 2.0 and 3.0 Co-Simulation), checked against the binary.
FMU2 := fmu/SccLBox.fmu
FMU3 := fmu/SccLBox-fmi3.fmu
SLUMP_FMU2 := fmu/SccSlumpFlow.fmu
SLUMP_FMU3 := fmu/SccSlumpFlow-fmi3.fmu
export SCC_FMU2 := $(CURDIR)/$(FMU2)
export SCC_FMU3 := $(CURDIR)/$(FMU3)
export SCC_SLUMP_FMU2 := $(CURDIR)/$(SLUMP_FMU2)
export SCC_SLUMP_FMU3 := $(CURDIR)/$(SLUMP_FMU3)

fmu: build
	$(RELEASE)/scc-fmu --xml modelDescription/fmi2.xml --binary $(LIB) --out $(FMU2)
	$(RELEASE)/scc-fmu --xml modelDescription/fmi3.xml --binary $(LIB) --out $(FMU3)
	$(RELEASE)/scc-fmu --xml modelDescription/SccSlumpFlow-fmi2.xml --binary $(LIB) --out $(SLUMP_FMU2)
	$(RELEASE)/scc-fmu --xml modelDescription/SccSlumpFlow-fmi3.xml --binary $(LIB) --out $(SLUMP_FMU3)

## The prediction chain for the six C mixes, through the FMUs with fmpy: (tau_y, eta) fitted
## from each mix's slump test (scc_rheology_from_slump_flow), then the L-box at its defaults
## to rest and the J-ring, beside Table 5.4 (tools/slump_validate.py; docs/validation/).
## About 40 min on 2 cores.
validate-slump: fmu $(VENV)/.installed
	$(VPY) tools/slump_validate.py

## The FMU against the six C mixes at validation resolution (3D, 12.5 mm, both yield stresses):
## writes docs/fmu-validation.md, .csv and .svg. Long: about an hour on 2 cores.
VALIDATE_ARGS ?= --spacing 12.5e-3
validate-fmu: fmu $(VENV)/.installed
	$(VPY) tools/fmu_validate.py $(VALIDATE_ARGS)

## The whole pytest suite under valgrind memcheck, FMU cases at their coarsest (SCC_FMU_COARSE=1),
## CPython's own uninitialised-value reports suppressed; then the libscc frames are counted.
## About 20 min on 2 cores; not part of `make test`.
MEMCHECK_DIR := target/memcheck
memcheck-python: fmu $(VENV)/.installed $(CBINDGEN)
	rm -rf $(MEMCHECK_DIR) && mkdir -p $(MEMCHECK_DIR)
	SCC_FMU_COARSE=1 PYTHONMALLOC=malloc valgrind --tool=memcheck --error-exitcode=99 \
		--trace-children=yes --trace-children-skip='*cbindgen*,*ldconfig*' \
		--suppressions=tests/python/valgrind-cpython.supp --leak-check=full \
		--show-leak-kinds=definite --errors-for-leak-kinds=definite --num-callers=40 \
		--log-file=$(MEMCHECK_DIR)/vg.%p.log \
		$(VPY) -m pytest -q -p no:cacheprovider tests/python
	$(PYTHON) tools/memcheck_summary.py --strict $(MEMCHECK_DIR)/vg.*.log

## A second, independent importer: the `fmi` crate (rust-fmi) loads and runs both archives
## (tests/importer, its own crate and target dir; its bindgen build needs libclang).
IMPORTER := target/importer/release/scc-fmu-importer
test-importer: fmu libclang
	cd tests/importer && $(CARGO) fmt --check && \
		$(CARGO) build --release --locked --target-dir $(CURDIR)/target/importer
	$(IMPORTER) $(FMU2) $(FMU3) $(SLUMP_FMU2) $(SLUMP_FMU3)

## libclang for the importer's bindgen build: found, or installed with apt-get as root (one line
## says so first); anyone else is told what to install.
libclang:
	@if [ -n "$$LIBCLANG_PATH" ] || ls /usr/lib/llvm-*/lib/libclang.so* /usr/lib/*/libclang-[0-9]*.so* >/dev/null 2>&1; then \
		exit 0; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
		echo "libclang not found: installing libclang-dev with apt-get (needed by the fmi crate's bindgen build)"; \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libclang-dev >/dev/null; \
	else \
		echo "error: the importer test (tests/importer) needs libclang for bindgen and it was not found." >&2; \
		echo "  install it, e.g. 'sudo apt-get install libclang-dev' (Debian/Ubuntu), or set LIBCLANG_PATH" >&2; \
		echo "  to the folder that holds libclang.so." >&2; \
		exit 1; \
	fi

## The committed tree alone, as CI checks it: a clone in an empty temporary folder builds and
## runs a coarse 2D L-box (tools/bare_clone_check.sh).
bare-clone:
	bash tools/bare_clone_check.sh

bench: build
	$(CARGO) bench

clean:
	$(CARGO) clean
	rm -rf fmu target/c
