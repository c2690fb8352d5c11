# robotsp: every command installs what it needs into .venv first, from the lock file requirements.lock
# (re-installs when the lock or pyproject.toml changes). `make lock` re-resolves the lock from pyproject.toml.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
UV     := $(VENV)/bin/uv
LOCK   := requirements.lock
STAMP  := $(VENV)/.installed-stamp
# Step 1's kernels compiled ahead of time (robotsp.tsp.ahead_of_time): a fresh process then need not start numba
AOT    := robotsp/tsp/_neighbour_kernels_aot$(shell $(if $(wildcard $(PY)),$(PY),$(PYTHON)) -c 'import sysconfig; print(sysconfig.get_config_var("EXT_SUFFIX"))')
READY  := $(STAMP) $(AOT)
QUICK  ?=
# ALLOW_DIRTY=1: let `make figures` overwrite the committed results from a tree with uncommitted changes
ALLOW_DIRTY ?=
# NO_UV=1: install with pip alone; UPGRADE=1: `make lock` moves every pin to the newest allowed version
NO_UV  ?=
UPGRADE ?=
# LAB_ARGS: extra arguments for `jupyter lab`, e.g. LAB_ARGS="--no-browser --port 8890"
LAB_ARGS ?=
# the lock is resolved for the reference platform of the committed results
LOCK_PYTHON   := 3.11
LOCK_PLATFORM := x86_64-manylinux_2_28
UV_VERSION     = $(shell sed -n 's/^uv==\([^ ]*\).*/\1/p' $(LOCK) 2>/dev/null)

.PHONY: test bench figures lab lock clean install
.DELETE_ON_ERROR:

install: $(READY)

# uv (the version the lock pins, put into the venv by pip) installs the lock in seconds; pip is the fallback.
# --no-deps: the lock already lists every package, transitive ones included, each with its hashes.
# --compile-bytecode, as pip does: else, with PYTHONDONTWRITEBYTECODE set, every process recompiles its imports.
$(STAMP): pyproject.toml $(LOCK)
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@if [ -z "$(NO_UV)" ] && [ -n "$(UV_VERSION)" ] && { [ "$$($(UV) --version 2>/dev/null | cut -d' ' -f2)" = "$(UV_VERSION)" ] || \
	    $(PY) -m pip install -q --disable-pip-version-check uv==$(UV_VERSION); }; then \
	  echo "installing $(LOCK) with uv"; \
	  $(UV) pip install -q --python $(PY) --compile-bytecode --require-hashes --no-deps -r $(LOCK) && \
	  $(UV) pip install -q --python $(PY) --no-deps -e .; \
	else \
	  echo "installing $(LOCK) with pip"; \
	  $(PY) -m pip install -q --upgrade pip && \
	  $(PY) -m pip install -q --require-hashes --no-deps -r $(LOCK) && \
	  $(PY) -m pip install -q --no-deps -e .; \
	fi
	$(PY) -m ipykernel install --sys-prefix --name python3 >/dev/null
	@$(MAKE) --no-print-directory git-filters
	@touch $@

$(AOT): $(STAMP) robotsp/tsp/neighbour_kernels.py robotsp/tsp/tour_kernels.py robotsp/tsp/ahead_of_time.py
	$(PY) -m robotsp.tsp.ahead_of_time

# notebooks stay output-free in git: the nbstripout clean filter of .gitattributes, set up in this checkout only
# (skipped outside a git checkout); a work tree without .venv/bin/nbstripout passes notebooks through as they are.
# The index is refreshed first: in a fresh clone every entry is "racily clean" until then, and the first git
# status would run the filter on every notebook (about 40 s here; once per process that cannot take the lock)
.PHONY: git-filters
git-filters:
	@if [ "$$(git rev-parse --show-toplevel 2>/dev/null)" = "$(CURDIR)" ]; then \
	  git update-index -q --refresh >/dev/null || true; \
	  git config filter.nbstripout.clean \
	    'f=$(VENV)/bin/nbstripout; if [ -x "$$f" ]; then exec "$$f" --keep-id; else exec cat; fi' && \
	  git config filter.nbstripout.smudge cat; \
	fi

# re-resolve the lock from pyproject.toml (keeping the current pins where they still fit, unless UPGRADE=1),
# then write its versions into environment.md's table
lock:
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@test -x $(UV) || $(PY) -m pip install -q --disable-pip-version-check uv$(if $(UV_VERSION),==$(UV_VERSION))
	$(UV) pip compile pyproject.toml --extra dev --python-version $(LOCK_PYTHON) \
	  --python-platform $(LOCK_PLATFORM) --generate-hashes --custom-compile-command "make lock" \
	  $(if $(UPGRADE),--upgrade) -q -o $(LOCK)
	$(PY) tools/lock_versions.py $(LOCK) environment.md

# Lint and format first (seconds). Then Step 1's numba kernels into their cache (a few seconds; nearly every
# test needs them), and the tests on every core (pytest-xdist; worksteal keeps both cores busy to the end)
# while RoboTSP+'s kernels compile (about 25 s when they are not cached) and pyright runs beside them: a test
# process wanting RoboTSP+'s kernels before they are cached waits for the one compiling them
# (robotsp.kernel_lock). pyright's report follows the tests'; any of the three failing fails the target.
# pytest exits 5 when it collects no test: that is a failure of the suite, reported as such.
# PYTHONDONTWRITEBYTECODE is cleared for these processes: else each of the suite's Python processes
# (test workers, CLI runs, notebook kernels) compiles robotsp's sources and re-writes the tests' asserts anew
test: export PYTHONDONTWRITEBYTECODE =
test: $(READY)
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .
	@log=$$(mktemp -d); $(PY) -m robotsp.kernels gtsp > $$log/gtsp 2>&1 & g=$$!; \
	  $(VENV)/bin/pyright > $$log/pyright 2>&1 & p=$$!; \
	  $(PY) -m robotsp.kernels tsp && $(PY) -m pytest -q -n auto --dist worksteal; rc=$$?; \
	  if [ $$rc -eq 5 ]; then echo "pytest collected no tests"; fi; \
	  wait $$g || rc=1; cat $$log/gtsp; wait $$p || rc=1; cat $$log/pyright; rm -rf $$log; exit $$rc

# pyright (basic) on the files [tool.pyright] lists in pyproject.toml
.PHONY: typecheck
typecheck: $(STAMP)
	$(VENV)/bin/pyright

bench: $(READY)
	$(PY) -m robotsp.bench

# JupyterLab on notebooks/ with the project's kernel (python3 of .venv); stop it with Ctrl-C.
# Jupyter refuses to run as root unless told (containers, CI machines)
lab: $(READY)
	$(VENV)/bin/jupyter lab --ServerApp.root_dir=notebooks $(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_ARGS)

include notebooks/notebooks.mk

# after a full run, the README's provenance block is rewritten from the new results' sidecars
ifeq ($(QUICK),)
.PHONY: readme-provenance
figures: readme-provenance
readme-provenance: $(NB_OUTPUTS) $(NB_FIGURES)/tour.png
	$(PY) tools/provenance.py readme
endif

clean:
	rm -rf build
