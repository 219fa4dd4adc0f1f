# pdcgm pipelines: chain the tools from generated (or scanned) particles to the report.
#
# Every step is a file target, so `make -j N` runs independent samples side by side, and a
# re-run redoes only what is missing or out of date. Every random step takes its seed from a
# variable, so a run is reproducible. Override any variable on the command line, e.g.
#   make -C pipelines quickstart OUT=/tmp/q THREADS=2
#
# Targets
#   quickstart  the README's main job on the embedded default (generated particles):
#               particles + the pure-cement cylinder test → $(OUT)/quickstart/report/
#   particles   rockgen → mesh2points: $(OUT)/particles/particles.h5
#   cylinder    pure-cement cylinder D 50 × H 100 mm → pdsolve → postproc
#   calibrate   cement critical stretch such that the cylinder's UCS is 85 ± 1 MPa (paper
#               §4.2) → $(OUT)/calibration/cement.mk, read by every later target
#   rate-study  the cylinder at RATES strain rates → $(OUT)/rate-study/rate_study.csv
#   clean       remove $(OUT)

ROOT    := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/..)
BIN     ?= $(ROOT)/build/tools
OUT     ?= $(ROOT)/out
THREADS ?= 0            # OpenMP threads per tool (0 = all cores)
SEED    ?= 1

# --- particles (DESIGN.md §4: 70 particles of 14–20 mm) -----------------------------------
ROCKS         ?= 70
ROCK_SIZE     ?= 0.014:0.020
ROCK_SPACING  ?= 0.003
ROCK_METHOD   ?= tet

# --- the cement cylinder (paper §4.2: D 5 × H 10 cm, E 20 GPa, ν 0.2, δ 10 mm) -------------
CYL_SIZE      ?= 0.05:0.1
CYL_SPACING   ?= 0.0033
# The calibrated cement s_c: from `make calibrate` when it has run, else the committed value
# (made by the same script, see the file).
CALIBRATION   ?= $(firstword $(wildcard $(OUT)/calibration/cement.mk) $(ROOT)/data/calibration/cement.mk)
include $(CALIBRATION)
# 1/s: the rate study of the cylinder shows UCS within 0.5 % of 0.5/s (docs/pipelines.md);
# the paper's 0.01/s costs 100× the steps.
STRAIN_RATE   ?= 1
MAX_STRAIN    ?= 0.02
RATES         ?= 4 2 1 0.5

T := --threads $(THREADS)
# Steps run side by side under make -j: OpenMP threads must not spin-wait for a descheduled
# partner (measured: 10× slower at 2 threads on a loaded 2-core machine).
export OMP_WAIT_POLICY ?= passive

.PHONY: quickstart particles cylinder calibrate rate-study clean
.DELETE_ON_ERROR:
.SECONDARY:

quickstart: $(OUT)/particles/particles.h5 $(OUT)/quickstart/report/summary.csv
	@echo "quickstart: report in $(OUT)/quickstart/report"
	@cat $(OUT)/quickstart/report/summary.csv

particles: $(OUT)/particles/particles.h5
cylinder: $(OUT)/cylinder/report/summary.csv

$(OUT)/particles/rocks/rocks.csv:
	@mkdir -p $(@D)
	$(BIN)/rockgen -n $(ROCKS) --size $(ROCK_SIZE) --seed $(SEED) -o $(@D) $(T) -q

$(OUT)/particles/particles.h5: $(OUT)/particles/rocks/rocks.csv
	$(BIN)/mesh2points $(OUT)/particles/rocks/*.stl --method $(ROCK_METHOD) \
	  --spacing $(ROCK_SPACING) -o $@ $(T) -q

# The pure-cement cylinder, lattice points (exact flat ends), loaded between rigid platens.
$(OUT)/%/cylinder.stl:
	@mkdir -p $(@D)
	$(BIN)/rockgen --cylinder $(CYL_SIZE) -o $@ -q

$(OUT)/%/cylinder.h5: $(OUT)/%/cylinder.stl
	$(BIN)/mesh2points $< --method lattice --spacing $(CYL_SPACING) --material cement \
	  --critical-stretch $(CEMENT_SC) -o $@ $(T) -q

$(OUT)/%/cylinder-sample.h5: $(OUT)/%/cylinder.h5
	$(BIN)/cement $< --scheme none --platens rigid -o $@ -q

$(OUT)/%/cylinder-result.h5: $(OUT)/%/cylinder-sample.h5
	$(BIN)/pdsolve $< -o $@ --strain-rate $(STRAIN_RATE) --max-strain $(MAX_STRAIN) $(T)

$(OUT)/%/report/summary.csv: $(OUT)/%/cylinder-result.h5
	$(BIN)/postproc $^ -o $(@D) --measured $(ROOT)/data/experiments/paper_measured.csv

calibrate:
	BIN=$(BIN) STRAIN_RATE=$(STRAIN_RATE) CYL_SPACING=$(CYL_SPACING) CYL_SIZE=$(CYL_SIZE) \
	  THREADS=$(THREADS) $(ROOT)/pipelines/calibrate.sh $(OUT)/calibration

rate-study: $(OUT)/rate-study/cylinder-sample.h5
	BIN=$(BIN) THREADS=$(THREADS) MAX_STRAIN=$(MAX_STRAIN) \
	  $(ROOT)/pipelines/rate_study.sh $< $(OUT)/rate-study $(RATES)

clean:
	rm -rf $(OUT)
