# `make figures`: run every notebook with papermill (executed copies in git-ignored build/), then the
# static Meshcat page and its screenshot (`make chromium` installs the browser it needs). `make figures QUICK=1`: small sizes (notebooks/params/quick/),
# everything under build/quick/ so the committed full-size results and figures stay untouched.
# One rule per notebook, so `make -j2 figures` runs independent notebooks side by side.
# Included by the top-level Makefile, which defines PY, STAMP, READY, QUICK and .DELETE_ON_ERROR.

NB_DIR      := notebooks
NB_NAMES    := 00_demo 01_tsp_solvers 02_metrics 03_discretization 04_comparison 05_illustrations 06_robots \
               07_reproduction
NB_TIMEOUT  ?= 3600
NB_DEPS     := $(wildcard robotsp/*.py robotsp/*/*.py) $(READY)

ifeq ($(QUICK),)
NB_BUILD    := build
NB_RESULTS  := data/results
NB_FIGURES  := figures
NB_PARAMS    :=
else
NB_BUILD    := build/quick
NB_RESULTS  := build/quick/results
NB_FIGURES  := build/quick/figures
NB_PARAMS    = $(NB_DIR)/params/quick
endif

NB_OUTPUTS  := $(NB_NAMES:%=$(NB_BUILD)/%.ipynb)
# papermill -f <yaml> when this mode has a parameter file for the notebook (full size: the notebooks' defaults)
nb_yaml      = $(if $(NB_PARAMS),$(if $(wildcard $(NB_PARAMS)/$(1).yaml),-f $(NB_PARAMS)/$(1).yaml))
# run one notebook ($1: name, $2: extra papermill arguments) and say how long it took
nb_run       = @mkdir -p $(NB_BUILD); start=$$(date +%s); \
	$(PY) -m papermill $(NB_DIR)/$(1).ipynb $@ -k python3 --cwd $(CURDIR) --execution-timeout $(NB_TIMEOUT) \
	  --no-progress-bar --log-level WARNING $(call nb_yaml,$(1)) $(2); rc=$$?; \
	echo "$(1): $$(( $$(date +%s) - start )) s"; exit $$rc

figures: $(NB_OUTPUTS) $(NB_FIGURES)/tour.png

# A full run overwrites the committed results: only from a clean tree (tools/provenance.py check-clean), so that
# their sidecars name a real commit; ALLOW_DIRTY=1 overrides, and the sidecars then record a dirty tree.
ifeq ($(QUICK)$(ALLOW_DIRTY),)
$(NB_OUTPUTS) $(NB_FIGURES)/tour.png: | nb-clean-tree
endif
.PHONY: nb-clean-tree
nb-clean-tree: $(STAMP)
	@$(PY) tools/provenance.py check-clean

$(NB_BUILD)/00_demo.ipynb: $(NB_DIR)/00_demo.ipynb $(wildcard $(NB_PARAMS)/00_demo.yaml) $(NB_DEPS)
	$(call nb_run,00_demo,-p viewer False -p html_path $(NB_BUILD)/demo.html)

$(NB_BUILD)/0%.ipynb: $(NB_DIR)/0%.ipynb $(NB_DEPS)
	$(call nb_run,0$*,-p results_dir $(NB_RESULTS) -p figures_dir $(NB_FIGURES))

# the reproduction report reads the result tables the studies write
$(NB_BUILD)/07_reproduction.ipynb: $(foreach n,01_tsp_solvers 02_metrics 03_discretization 04_comparison,$(NB_BUILD)/$(n).ipynb)

# a notebook's parameter file, when it has one, is a prerequisite too
$(foreach n,$(NB_NAMES),$(eval $(NB_BUILD)/$(n).ipynb: $(wildcard $(NB_PARAMS)/$(n).yaml)))

# solve (Steps 1-3) into build/, then draw that saved solution and its trajectory as the page and its still;
# the still needs a headless browser: order-only, so an installed one never makes tour.png out of date
$(NB_FIGURES)/tour.png: $(NB_DEPS) | chromium
	@mkdir -p $(NB_FIGURES) $(NB_BUILD); start=$$(date +%s); \
	$(PY) -m robotsp.cli solve $(if $(QUICK),--first 25) --quiet \
	  --out $(NB_BUILD)/tour.json --trajectory $(NB_BUILD)/tour.csv && \
	$(PY) -m robotsp.cli viz $(NB_BUILD)/tour.json --trajectory $(NB_BUILD)/tour.csv \
	  --html $(NB_FIGURES)/tour.html --png $@ --quiet; rc=$$?; \
	echo "solve + viz (tour.html, tour.png): $$(( $$(date +%s) - start )) s"; exit $$rc

# Chromium for the still: Debian's package, installed with apt-get when missing and running as root.
CHROMIUM_NAMES := chromium chromium-browser google-chrome google-chrome-stable
.PHONY: chromium
chromium:
	@for b in $(CHROMIUM_NAMES); do command -v $$b >/dev/null 2>&1 && exit 0; done; \
	if [ "$$(id -u)" != 0 ] || ! command -v apt-get >/dev/null 2>&1; then \
	  echo "Chromium is missing and installing it needs root and apt-get: sudo make chromium," \
	    "or install chromium (or Chrome) some other way" >&2; exit 1; \
	fi; \
	export DEBIAN_FRONTEND=noninteractive; \
	apt-get install -y -q --no-install-recommends chromium || \
	  { apt-get update -q && apt-get install -y -q --no-install-recommends chromium; }
