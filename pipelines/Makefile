# pdcgm pipelines: chain the tools from generated (or scanned) particles to the report.
#
# Every step is a file target, so `make -j N` runs independent samples side by side, and a
# re-run redoes only what is missing or out of date. Every random step takes its seed from a
# variable, so a run is reproducible. Override any variable on the command line, e.g.
#   make -C pipelines quickstart OUT=/tmp/q THREADS=2
#
# Targets (docs/pipelines.md gives their run times)
#   quickstart  the README's main job on the embedded default (generated particles):
#               70 rocks → packing → one cemented sample per scheme and the pure-cement
#               cylinder, each loaded to failure → $(OUT)/quickstart/report/
#   smoke       the same chain, small and coarse (≤ 5 min on 2 cores; CI runs it)
#   particles   rockgen → mesh2points: $(OUT)/particles/particles.h5
#   packing     pack: $(OUT)/packings/seed1/packing.h5
#   cylinder    the pure-cement and the granite cylinders D 50 × H 100 mm → pdsolve → postproc
#   calibrate   cement and granite critical stretches such that their cylinders' UCS are 85 and
#               150 ± 1 MPa (paper §3, §4.2), made afresh → $(OUT)/calibration/<material>-KEY.mk;
#               any other target uses the committed one for its resolution or makes it first
#   scheme1 scheme2 scheme3
#               the paper's sweeps: SCHEMEn_FRACTIONS × REPLICATES samples → $(OUT)/schemeN/report/
#   paper       the three sweeps and the cylinder in one report → $(OUT)/paper/report/, with
#               the paper's figure types and its claims checked (paper_check.txt)
#   smoke-paper `paper` at the smoke's size, two fractions per scheme, two replicates
#               → $(OUT)/smoke/paper/report/ (CI's test of the campaign's whole path)
#   brazilian   Brazilian discs (indirect tension) of BRAZILIAN_SAMPLES and the pure cement
#               → $(OUT)/brazilian/report/; smoke-brazilian: at the smoke's size
#   rate-study  the cylinder at RATES strain rates → $(OUT)/rate-study/rate_study.csv
#   convergence the quickstart's samples at CONV_SPACINGS, recalibrated at each
#               → $(OUT)/convergence/convergence.{csv,png}
#   timestep-study the quickstart's samples × 3 seeds at TS_VARIANTS time steps
#               → $(OUT)/timestep/timestep.{csv,txt}
#   clean       remove $(OUT)
#
# SCHEDULER=slurm submits the sweeps (scheme1/2/3, paper, smoke, brazilian, triaxial) to Slurm as job arrays
# (pipelines/slurm_sweep.sh); otherwise they run here under make -j. RANKS=N runs each pdsolve
# on N MPI ranks (docs/pipelines.md).

ROOT    := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/..)
BIN     ?= $(ROOT)/build/tools
# The particles: rockgen (generated, the default) or nist (the 24 CT-scanned NIST MA111
# particles shipped in data/particles/nist-ma111, repeated to ROCKS and scaled, see below).
PARTICLES ?= rockgen
OUT     ?= $(ROOT)/out$(if $(filter nist,$(PARTICLES)),/nist)
# OpenMP threads per tool (0 = all cores); the seed of the generated rocks; local (make -j)
# or slurm (sweeps as sbatch job arrays).
THREADS ?= 0
SEED    ?= 1
SCHEDULER ?= local
# MPI ranks per pdsolve run (docs/mpi.md: the same result on any count), each with THREADS
# threads, started by MPIRUN; 1: one process, no launcher. Under SCHEDULER=slurm each sample's
# task asks for RANKS tasks.
RANKS   ?= 1
MPIRUN  ?= mpirun

# --- particles (DESIGN.md §4: particles of 14–20 mm; the paper packs 70, we pack more in a
# wider mould and cut the sample from the dense interior: docs/pipelines.md) ---------------
ROCKS         ?= 100
ROCK_SIZE     ?= 0.014:0.020
# Lattice points at δ = 3h: the LPS is validated there and tet points cost ≈ 300× more per
# sample (docs/performance.md). Rocks and cement share the spacing so the sample is uniform.
SPACING       ?= 0.0033
HORIZON       ?= 0.01
ROCK_METHOD   ?= lattice
ROCK_SPACING  ?= $(SPACING)
# PARTICLES=nist: the scans' equivalent-sphere diameters span 12.0–19.8 mm (mean 15.06 mm), a
# wider ratio (1.65) than ROCK_SIZE's 14–20 mm (1.43), so no one factor maps both ends: every
# particle is scaled by one factor that gives the set ROCK_SIZE's mean diameter (1.129 for the
# paper's 14–20 mm: 13.5–22.4 mm).
NIST_DIR      ?= $(ROOT)/data/particles/nist-ma111
NIST_SCALE    ?= $(shell echo $(ROCK_SIZE) | awk -F: '{printf "%.4g", ($$1 + $$2) / 2 / 0.01506}')

# --- packing (paper §4.1: μ 0.5, an isotropic body force |f| = ρg) --------------------------
# The paper's 70 particles in a mould as wide as the sample give samples of 0.32 rock: the
# wall's loose layer fills most of a 50 mm cross-section of 17 mm rocks. 100 particles pulled
# towards the axis of a mould 1.5 × D wide form a column ≈ 190 mm tall held off the floor (its
# rocks barely touch the wall), and cement cuts the sample from its dense interior: 0.509–0.521 rock
# over seeds 1–3 (docs/pipelines.md, docs/cement.md "Cut window").
PACK_COUNT    ?= $(ROCKS)
PACK_MOULD    ?= 0.075
PACK_FRICTION ?= 0.5
PACK_MODEL    ?= rigid
PACK_BODY_FORCE ?= isotropic
# Contact balls' spacing on the rocks [m]; 0: pack's default, the particles' surface-point
# spacing (3.3 mm here, 0.19 d̄). The packing's density depends on it: the smoke's 2 mm points
# on 8.8 mm rocks (0.23 d̄) packed to 0.47 rock, at 0.19 d̄ to 0.50–0.52 (docs/pipelines.md).
PACK_BALL_SPACING ?= 0

# --- samples (paper §4.3: D 50 × H 100 mm cut from the packing) ---------------------------
DIAMETER      ?= 0.05
HEIGHT        ?= 0.1
PLATENS       ?= body
# Points of different bodies (touching rocks, rock and cement) at least this × SPACING apart:
# nearly coincident points make contact pairs that start in violent overlap or need a tiny
# time step (pd/thin_close_points.hpp).
MIN_POINT_DISTANCE ?= 0.5
CEMENT_METHOD ?= lattice
# The paper's fractions (DESIGN.md §4). Scheme 1's 30 % needs wider bonds than the default
# cap (docs/cement.md): BOND_RADIUS_<fraction> passes --max-bond-radius. Its 50 % is the
# paper's two-phase sample, every void filled (§5.1): FILL_SAMPLES lists the SCHEME/FRACTION
# samples made by cement --fill-voids, whose cement fraction is then the sample's void
# fraction (≈ 0.48 at our 0.52 rock; the fraction names the paper's point).
SCHEME1_FRACTIONS ?= 0.02 0.05 0.1 0.15 0.3 0.5
SCHEME2_FRACTIONS ?= 0.065 0.115 0.165 0.215 0.265 0.365
SCHEME3_FRACTIONS ?= 0.165 0.215 0.265 0.365 0.415
BOND_RADIUS_0.3   ?= 0.75
FILL_SAMPLES      ?= bonds/0.5
# Samples per fraction: packings (and cement seeds) 1..REPLICATES. PACKING_SEED=K cuts every
# sample from packing K instead (cement seeds still 1..REPLICATES), from PACKINGS_DIR.
REPLICATES        ?= 1
PACKING_SEED      ?=
PACKINGS_DIR      ?= $(OUT)/packings
# 1: every rock of a sample gets new points at SPACING (cement --rediscretise-rocks), so a
# packing made at another spacing serves; default: rocks wholly inside keep the packing's.
REDISCRETISE_ROCKS ?= 0
QUICK_SAMPLES     ?= bonds/0.15 clogs/0.265 clogs-defects/0.265

# --- the calibration cylinders (paper §3, §4.2: D 5 × H 10 cm of cement, and of granite) ----
CYL_SIZE      ?= 0.05:0.1
CYL_SPACING   ?= $(SPACING)
CYL_METHOD    ?= lattice
# s_c of the rock–cement bonds = INTERFACE_FACTOR × the cement's (cement --interface-factor:
# the interfacial zone is weaker than the paste; docs/validation.md measures its effect).
INTERFACE_FACTOR ?= 0.5

# --- the PD model (DESIGN §3.1) -------------------------------------------------------------
# affine: LPS with the shape-tensor surface correction (pdsolve's default): the calibration
# cylinders read E within 0.3 % of the material's, where plain LPS (none) reads them 8 % stiff;
# 1.6× the loop time (docs/validation.md §1). Part of the calibration key.
SURFACE_CORRECTION ?= affine

# --- loading ------------------------------------------------------------------------------
# 1/s: the rate study of the cylinder shows UCS within 0.5 % of 0.5/s (docs/pipelines.md);
# the paper's 0.01/s costs 100× the steps.
STRAIN_RATE   ?= 1
MAX_STRAIN    ?= 0.02
RATES         ?= 4 2 1 0.5

# --- calibration (paper §3, §4.2) ---------------------------------------------------------
# CEMENT_SC and ROCK_SC: the critical stretches with which a cylinder of cement alone has the
# measured UCS of 85 MPa and one of granite alone 150 MPa, at this resolution. A calibration
# belongs to (spacing, horizon, strain rate, cylinder size, point method, PD model): its file is named
# after them (CAL_KEY) and says which it is (<PREFIX>_SC_KEY), so another resolution never
# silently reuses it. Used: the one made here by `make calibrate` (OUT/calibration/), else the
# committed one (data/calibration/, made by the same script), else one is made here first
# (make remakes an included file it has a rule for).
CAL_KEY := h$(CYL_SPACING)-d$(HORIZON)-r$(STRAIN_RATE)-s$(subst :,x,$(CYL_SIZE))-$(CYL_METHOD)-$(SURFACE_CORRECTION)
calibration_file = $(firstword $(wildcard $(OUT)/calibration/$(1)-$(CAL_KEY).mk \
                     $(ROOT)/data/calibration/$(1)-$(CAL_KEY).mk) $(OUT)/calibration/$(1)-$(CAL_KEY).mk)
CEMENT_CALIBRATION := $(call calibration_file,cement)
ROCK_CALIBRATION   := $(call calibration_file,rock)
CALIBRATIONS       := $(CEMENT_CALIBRATION) $(ROCK_CALIBRATION)
# Goals that need no s_c do not calibrate.
ifneq ($(if $(MAKECMDGOALS),$(filter-out clean calibrate particles packing print-%,$(MAKECMDGOALS)),default),)
ifeq ($(strip $(SCHEDULER)),slurm)
# Array tasks would each calibrate side by side: calibrate once before submitting.
$(foreach c,$(CALIBRATIONS),$(if $(wildcard $(c)),,$(error no calibration $(c) for this resolution \
  ($(CAL_KEY)): run `make -C pipelines calibrate` with the same variables first)))
endif
include $(CALIBRATIONS)
# (Checked once the file exists: make reads it, remakes it if missing, and reads it again.)
check_calibration = $(if $(wildcard $(1)),$(if $(filter $(CAL_KEY),$(2)),,$(error $(1) is a calibration \
  for '$(2)', not for this run's $(CAL_KEY): remove it and run `make -C pipelines calibrate`)))
$(call check_calibration,$(CEMENT_CALIBRATION),$(CEMENT_SC_KEY))
$(call check_calibration,$(ROCK_CALIBRATION),$(ROCK_SC_KEY))
endif
# More pdsolve options for the CGM samples, e.g. SOLVE_FLAGS="--mass-scaling bonds" for
# fine, contact-dominated samples (3× fewer steps on a 210k-point sample, docs/solver.md §5).
SOLVE_FLAGS   ?=
# More cement options for the samples, e.g. CEMENT_FLAGS="--drop-unresolved" (docs/solver.md §5).
CEMENT_FLAGS  ?=
MEASURED      ?= $(ROOT)/data/experiments/paper_measured.csv

# --- smoke: the whole chain, half size and coarse (≤ 5 min on 2 cores) ---------------------
# ε̇ = 4/s: a wave crosses the smoke's H 30 mm samples and D 25 × H 50 mm cylinder in 0.3 and
# 0.5 × the time it crosses the quickstart's H 100 mm, so the loading per transit is that of
# 1.2/s and 2/s there (the rate study: 2/s within 0.1 % of 0.5/s on the cylinder). Calibrated
# at 4/s (data/calibration/*-r4-*: s_c 1 % above 2/s's, E the same).
SMOKE_SAMPLES ?= bonds/0.1 clogs/0.165 clogs-defects/0.265
SMOKE_VARS ?= ROCKS=70 ROCK_SIZE=0.007:0.010 SPACING=0.002 HORIZON=0.006 PACK_MOULD=0.0375 PACK_BALL_SPACING=0.00165 \
              DIAMETER=0.025 HEIGHT=0.03 CYL_SIZE=0.025:0.05 STRAIN_RATE=4 QUICK_SAMPLES="$(SMOKE_SAMPLES)"

T := --threads $(THREADS)
PDSOLVE = $(if $(filter-out 1,$(strip $(RANKS))),$(MPIRUN) -np $(RANKS) )$(BIN)/pdsolve \
  --surface-correction $(SURFACE_CORRECTION)
# Steps run side by side under make -j: OpenMP threads must not spin-wait for a descheduled
# partner (measured: 10× slower at 2 threads on a loaded 2-core machine).
export OMP_WAIT_POLICY ?= passive

seeds   = $(shell seq 1 $(REPLICATES))
# Result files of a scheme and its fractions: $(call results,SCHEME,FRACTIONS)
results = $(foreach f,$(2),$(foreach k,$(seeds),$(OUT)/samples/$(1)/$(f)/seed$(k)/result.h5))
quick_results = $(foreach s,$(QUICK_SAMPLES),$(OUT)/samples/$(s)/seed1/result.h5)
# Parts of a sample stem SCHEME/FRACTION/seedK.
stem_word = $(word $(2),$(subst /, ,$(1)))
# cement's options for sample SCHEME/FRACTION/seedK beyond the common ones: --fill-voids for
# FILL_SAMPLES, else --max-bond-radius BOND_RADIUS_<fraction> where that is set.
scheme_flags = $(if $(filter $(call stem_word,$(1),1)/$(call stem_word,$(1),2),$(FILL_SAMPLES)),--fill-voids,$(if \
  $(BOND_RADIUS_$(call stem_word,$(1),2)),--max-bond-radius $(BOND_RADIUS_$(call stem_word,$(1),2))))

SCHEME1_RESULTS = $(call results,bonds,$(SCHEME1_FRACTIONS))
SCHEME2_RESULTS = $(call results,clogs,$(SCHEME2_FRACTIONS))
SCHEME3_RESULTS = $(call results,clogs-defects,$(SCHEME3_FRACTIONS))
CYLINDER_RESULT = $(OUT)/cylinder/pure-cement.h5
GRANITE_RESULT  = $(OUT)/cylinder/granite.h5

.PHONY: quickstart smoke particles packing cylinder calibrate scheme1 scheme2 scheme3 paper \
        rate-study convergence timestep-study quick-sweep smoke-paper smoke-brazilian clean
.DELETE_ON_ERROR:
# What the pattern chains make on the way to a result (samples, packings, calibrations) is
# kept: CHAIN_FILES, listed as .SECONDARY at the end of this file (not a bare `.SECONDARY:`).
.SECONDEXPANSION:

smoke:
	$(MAKE) quickstart OUT=$(OUT)/smoke $(SMOKE_VARS)
# The campaign reduced to CI's size: it shares OUT/smoke (the packing, the calibration, the
# cylinder and the samples the smoke already made) and adds packing 2 and nine samples.
# Scheme 3 stops at 26.5 % here: the smoke's small samples hold at most ≈ 34.5 % of it.
SMOKE_PAPER_VARS ?= SCHEME1_FRACTIONS="0.1 0.15" SCHEME2_FRACTIONS="0.165 0.265" \
                    SCHEME3_FRACTIONS="0.165 0.265" REPLICATES=2 FILL_SAMPLES=
smoke-paper:
	$(MAKE) paper OUT=$(OUT)/smoke $(SMOKE_VARS) $(SMOKE_PAPER_VARS)
# `brazilian` at the smoke's size: half-size discs of SMOKE_BRAZILIAN_SAMPLES and the pure cement.
SMOKE_BRAZILIAN_VARS ?= DISC_SIZE=0.025:0.0125 BRAZILIAN_SAMPLES="clogs/0.165"
smoke-brazilian:
	$(MAKE) brazilian OUT=$(OUT)/smoke $(SMOKE_VARS) $(SMOKE_BRAZILIAN_VARS)

particles: $(OUT)/particles/particles.h5
packing: $(OUT)/packings/seed1/packing.h5
cylinder: $(OUT)/cylinder/report/summary.csv

ifeq ($(strip $(SCHEDULER)),slurm)
# One array task per sample; the report waits for all of them (pipelines/slurm_sweep.sh).
quickstart scheme1 scheme2 scheme3 paper brazilian triaxial:
	MAKEFILE=$(abspath $(firstword $(MAKEFILE_LIST))) $(ROOT)/pipelines/slurm_sweep.sh $@ $(OUT) $(MAKEOVERRIDES)
else
quickstart: $(OUT)/quickstart/report/summary.csv $(OUT)/cylinder/report/summary.csv
	@echo "quickstart: report in $(OUT)/quickstart/report; the calibration cylinders in $(OUT)/cylinder/report"
	@column -s, -t < $< | cut -c1-160
	@column -s, -t < $(OUT)/cylinder/report/summary.csv | cut -c1-160
scheme1: $(OUT)/scheme1/report/summary.csv
scheme2: $(OUT)/scheme2/report/summary.csv
scheme3: $(OUT)/scheme3/report/summary.csv
paper: $(OUT)/paper/report/summary.csv
endif

# Print the files a sweep needs, stage by stage (used by slurm_sweep.sh).
print-%-files:
	@echo $($*_FILES)
scheme1_RESULT_FILES = $(SCHEME1_RESULTS)
scheme2_RESULT_FILES = $(SCHEME2_RESULTS)
scheme3_RESULT_FILES = $(SCHEME3_RESULTS)
quickstart_RESULT_FILES = $(quick_results) $(CYLINDER_RESULT) $(GRANITE_RESULT)
paper_RESULT_FILES   = $(SCHEME1_RESULTS) $(SCHEME2_RESULTS) $(SCHEME3_RESULTS) $(CYLINDER_RESULT)
PACKING_FILES        = $(foreach k,$(seeds),$(OUT)/packings/seed$(k)/packing.h5)

# --- steps --------------------------------------------------------------------------------
$(OUT)/particles/rocks/rocks.csv:
	@mkdir -p $(@D)
	$(BIN)/rockgen -n $(ROCKS) --size $(ROCK_SIZE) --seed $(SEED) -o $(@D) $(T) -q

ifeq ($(strip $(PARTICLES)),nist)
$(OUT)/particles/particles.h5: $(wildcard $(NIST_DIR)/stl/*.stl)
	@mkdir -p $(@D)
	$(BIN)/mesh2points $^ --unit mm --repeat $(shell echo $$(( ($(ROCKS) + 23) / 24 ))) \
	  --scale-range $(NIST_SCALE):$(NIST_SCALE) --method $(ROCK_METHOD) \
	  --spacing $(ROCK_SPACING) --horizon $(HORIZON) -o $@ $(T) -q
else ifeq ($(strip $(PARTICLES)),rockgen)
$(OUT)/particles/particles.h5: $(OUT)/particles/rocks/rocks.csv
	$(BIN)/mesh2points $(OUT)/particles/rocks/*.stl --method $(ROCK_METHOD) \
	  --spacing $(ROCK_SPACING) --horizon $(HORIZON) -o $@ $(T) -q
else
$(error PARTICLES=$(PARTICLES): use rockgen (generated particles) or nist (the shipped CT scans))
endif

$(OUT)/packings/seed%/packing.h5: $(OUT)/particles/particles.h5
	@mkdir -p $(@D)
	$(BIN)/pack $< -o $@ --count $(PACK_COUNT) --mould-diameter $(PACK_MOULD) \
	  --friction $(PACK_FRICTION) --model $(PACK_MODEL) --body-force $(PACK_BODY_FORCE) --ball-spacing $(PACK_BALL_SPACING) --seed $* $(T) -q

# A sample SCHEME/FRACTION/seedK is cut from packing K with cement seed K.
# The packing a sample SCHEME/FRACTION/seedK ($*) is cut from (a prerequisite, expanded again
# by .SECONDEXPANSION) and cement's command that cuts it from $<: $(1) the specimen's shape and
# platens (a cylinder, a Brazilian disc), the rest the same for every test.
sample_packing = $(PACKINGS_DIR)/$$(if $(PACKING_SEED),seed$(PACKING_SEED),$$(call stem_word,$$*,3))/packing.h5
cement_sample = $(BIN)/cement $< -o $@ --scheme $(call stem_word,$*,1) --cement-fraction $(call stem_word,$*,2) \
  --seed $(patsubst seed%,%,$(call stem_word,$*,3)) $(1) \
  --spacing $(SPACING) --cement-method $(CEMENT_METHOD) --rock-method $(ROCK_METHOD) --cement-horizon $(HORIZON) \
  --cement-critical-stretch $(CEMENT_SC) --rock-critical-stretch $(ROCK_SC) \
  --interface-factor $(INTERFACE_FACTOR) --min-point-distance $(MIN_POINT_DISTANCE) \
  $(call scheme_flags,$*) $(CEMENT_FLAGS) \
  $(if $(filter 1,$(REDISCRETISE_ROCKS)),--rediscretise-rocks --rock-horizon $(HORIZON)) $(T) -q

$(OUT)/samples/%/sample.h5: $(sample_packing) $(CALIBRATIONS)
	@mkdir -p $(@D)
	$(call cement_sample,--diameter $(DIAMETER) --height $(HEIGHT) --platens $(PLATENS))

$(OUT)/samples/%/result.h5: $(OUT)/samples/%/sample.h5
	$(PDSOLVE) $< -o $@ --continue --strain-rate $(STRAIN_RATE) --max-strain $(MAX_STRAIN) $(SOLVE_FLAGS) $(T) -q

# The pure-cement cylinder, lattice points (exact flat ends), loaded between rigid platens.
$(OUT)/cylinder/cylinder.stl:
	@mkdir -p $(@D)
	$(BIN)/rockgen --cylinder $(CYL_SIZE) -o $@ -q

$(OUT)/cylinder/cylinder.h5: $(OUT)/cylinder/cylinder.stl $(CEMENT_CALIBRATION)
	$(BIN)/mesh2points $< --method $(CYL_METHOD) --spacing $(CYL_SPACING) --material cement \
	  --critical-stretch $(CEMENT_SC) --horizon $(HORIZON) -o $@ $(T) -q

$(OUT)/cylinder/sample.h5: $(OUT)/cylinder/cylinder.h5
	$(BIN)/cement $< --scheme none --platens rigid -o $@ -q

$(CYLINDER_RESULT): $(OUT)/cylinder/sample.h5
	$(PDSOLVE) $< -o $@ --continue --strain-rate $(STRAIN_RATE) --max-strain $(MAX_STRAIN) $(T) -q

# The granite cylinder (paper §3: UCS 150 MPa, E 55 GPa), the same way.
$(OUT)/cylinder/granite-points.h5: $(OUT)/cylinder/cylinder.stl $(ROCK_CALIBRATION)
	$(BIN)/mesh2points $< --method $(CYL_METHOD) --spacing $(CYL_SPACING) --material rock \
	  --critical-stretch $(ROCK_SC) --horizon $(HORIZON) -o $@ $(T) -q

$(OUT)/cylinder/granite-sample.h5: $(OUT)/cylinder/granite-points.h5
	$(BIN)/cement $< --scheme none --platens rigid -o $@ -q

$(GRANITE_RESULT): $(OUT)/cylinder/granite-sample.h5
	$(PDSOLVE) $< -o $@ --continue --strain-rate $(STRAIN_RATE) --max-strain $(MAX_STRAIN) $(T) -q

# --- reports ------------------------------------------------------------------------------
report = $(BIN)/postproc $(1) -o $(@D) --measured $(MEASURED) -q

$(OUT)/cylinder/report/summary.csv: $(CYLINDER_RESULT) $(GRANITE_RESULT)
	$(call report,$^)
$(OUT)/quickstart/report/summary.csv: $$(quick_results) $(CYLINDER_RESULT)
	$(call report,$^)
$(OUT)/scheme1/report/summary.csv: $(SCHEME1_RESULTS)
	$(call report,$^)
$(OUT)/scheme2/report/summary.csv: $(SCHEME2_RESULTS)
	$(call report,$^)
$(OUT)/scheme3/report/summary.csv: $(SCHEME3_RESULTS)
	$(call report,$^)
# The paper's report also checks the paper's claims (paper_check.txt, docs/postproc.md).
$(OUT)/paper/report/summary.csv: $(SCHEME1_RESULTS) $(SCHEME2_RESULTS) $(SCHEME3_RESULTS) $(CYLINDER_RESULT)
	$(call report,$^) --paper-check

calibrate_vars = BIN=$(BIN) STRAIN_RATE=$(STRAIN_RATE) CYL_SPACING=$(CYL_SPACING) CYL_SIZE=$(CYL_SIZE) \
  CYL_METHOD=$(CYL_METHOD) HORIZON=$(HORIZON) SURFACE_CORRECTION=$(SURFACE_CORRECTION) KEY=$(CAL_KEY) THREADS=$(THREADS)
# CAL_START_cement / CAL_START_rock: a first guess of s_c (calibrate.sh START), e.g. the value
# at a neighbouring resolution; empty: the script's bracket.
$(OUT)/calibration/%-$(CAL_KEY).mk:
	@mkdir -p $(@D)
	$(calibrate_vars) START=$(CAL_START_$*) MATERIAL=$* $(ROOT)/pipelines/calibrate.sh $@

# Both materials afresh at this resolution → OUT/calibration/ (copy the .mk and .csv files to
# data/calibration/ to commit them).
calibrate:
	@mkdir -p $(OUT)/calibration
	$(calibrate_vars) MATERIAL=cement $(ROOT)/pipelines/calibrate.sh $(OUT)/calibration/cement-$(CAL_KEY).mk
	$(calibrate_vars) MATERIAL=rock $(ROOT)/pipelines/calibrate.sh $(OUT)/calibration/rock-$(CAL_KEY).mk

# --- resolution convergence (docs/validation.md §5) ---------------------------------------
# The quickstart's samples (QUICK_SAMPLES), all cut from packing CONV_PACKING (made at this
# run's resolution), at each spacing of CONV_SPACINGS (coarse to fine) with δ = CONV_RATIO × h
# (this run's HORIZON/SPACING); every rock gets new points at h (REDISCRETISE_ROCKS=1: the
# packing's points are this run's h); both materials are recalibrated at every (h, δ), starting from
# this resolution's values. CONV_SEEDS cement seeds at the CONV_COARSE coarsest spacings, one at
# the finer. → $(OUT)/convergence/convergence.{csv,png} (pipelines/convergence.sh)
CONV_SPACINGS ?= 0.0033 0.0022 0.00165
CONV_RATIO    ?= $(shell awk 'BEGIN{printf "%.6g", $(HORIZON) / $(SPACING)}')
# CONV_HORIZON=δ: one horizon at every spacing instead (the paper's δ = 10 mm arm; the bonds
# per point grow as (δ/h)³).
CONV_HORIZON  ?=
CONV_SEEDS    ?= 3
CONV_COARSE   ?= 2
CONV_PACKING  ?= 1
conv_horizon   = $(or $(CONV_HORIZON),$(shell awk 'BEGIN{printf "%.4g", $(1) * $(CONV_RATIO)}'))
conv_seeds     = $(if $(filter $(1),$(wordlist 1,$(CONV_COARSE),$(CONV_SPACINGS))),$(CONV_SEEDS),1)
CONV_POINTS    = $(foreach h,$(CONV_SPACINGS),$(OUT)/convergence/h$(h)/quick-sweep/report/summary.csv)

convergence: $(OUT)/convergence/convergence.csv
$(OUT)/convergence/convergence.csv: $(CONV_POINTS)
	$(ROOT)/pipelines/convergence.sh $(OUT)/convergence $(CONV_SPACINGS)
# One spacing: a make of its own, whose calibration key is that (h, δ).
$(OUT)/convergence/h%/quick-sweep/report/summary.csv: $(PACKINGS_DIR)/seed$(CONV_PACKING)/packing.h5
	$(MAKE) -f $(abspath $(firstword $(MAKEFILE_LIST))) quick-sweep OUT=$(OUT)/convergence/h$* \
	  SPACING=$* HORIZON=$(call conv_horizon,$*) PACKINGS_DIR=$(abspath $(PACKINGS_DIR)) \
	  PACKING_SEED=$(CONV_PACKING) REDISCRETISE_ROCKS=1 REPLICATES=$(call conv_seeds,$*) \
	  CAL_START_cement=$(CEMENT_SC) CAL_START_rock=$(ROCK_SC)

# --- time-step study (docs/solver.md §5) ----------------------------------------------------
# The quickstart's samples × REPLICATES (default 3 here) under each of TS_VARIANTS: a quick-sweep
# each, with pdsolve's TS_FLAGS_<variant> added to SOLVE_FLAGS, all cut from the same packings
# (PACKINGS_DIR). The paired changes are against TS_REFERENCE (the smallest step).
# → $(OUT)/timestep/timestep.{csv,txt} (pipelines/timestep_study.sh)
TS_VARIANTS      ?= est0.7 est0.5 est0.35 meas0.5
TS_REFERENCE     ?= est0.35
TS_FLAGS_est0.7  ?=
TS_FLAGS_est0.5  ?= --safety-factor 0.5
TS_FLAGS_est0.35 ?= --safety-factor 0.35
TS_FLAGS_meas0.5 ?= --bond-step-bound measured --safety-factor 0.5 --min-body-points 4
TS_REPLICATES    ?= 3
timestep-study: $(OUT)/timestep/timestep.csv
$(OUT)/timestep/timestep.csv: $(foreach v,$(TS_VARIANTS),$(OUT)/timestep/$(v)/quick-sweep/report/summary.csv)
	$(ROOT)/pipelines/timestep_study.sh $(OUT)/timestep $(TS_REFERENCE) $(TS_VARIANTS)
$(OUT)/timestep/%/quick-sweep/report/summary.csv: $(foreach k,$(shell seq 1 $(TS_REPLICATES)),$(PACKINGS_DIR)/seed$(k)/packing.h5)
	$(MAKE) -f $(abspath $(firstword $(MAKEFILE_LIST))) quick-sweep OUT=$(OUT)/timestep/$* \
	  PACKINGS_DIR=$(abspath $(PACKINGS_DIR)) REPLICATES=$(TS_REPLICATES) SOLVE_FLAGS="$(SOLVE_FLAGS) $(TS_FLAGS_$*)"

# QUICK_SAMPLES × REPLICATES and the calibration they used → $(OUT)/quick-sweep/
QUICK_SWEEP_RESULTS = $(foreach s,$(QUICK_SAMPLES),$(foreach k,$(seeds),$(OUT)/samples/$(s)/seed$(k)/result.h5))
quick-sweep: $(OUT)/quick-sweep/report/summary.csv
$(OUT)/quick-sweep/report/summary.csv: $$(QUICK_SWEEP_RESULTS)
	$(call report,$^)
	printf '%s\n%s\n' spacing_m,horizon_m,cement_sc,cement_ucs_pa,cement_youngs_modulus_pa,rock_sc,rock_ucs_pa,rock_youngs_modulus_pa \
	  $(SPACING),$(HORIZON),$(CEMENT_SC),$(CEMENT_SC_UCS),$(CEMENT_SC_E),$(ROCK_SC),$(ROCK_SC_UCS),$(ROCK_SC_E) \
	  > $(OUT)/quick-sweep/calibration.csv

rate-study: $(OUT)/cylinder/sample.h5
	BIN=$(BIN) THREADS=$(THREADS) MAX_STRAIN=$(MAX_STRAIN) SURFACE_CORRECTION=$(SURFACE_CORRECTION) \
	  $(ROOT)/pipelines/rate_study.sh $< $(OUT)/rate-study $(RATES)

clean:
	rm -rf $(OUT)

# --- the Brazilian disc (indirect tension: ASTM D3967, ISRM 1978; docs/cement.md) -----------
# BRAZILIAN_SAMPLES (SCHEME/FRACTION, default the quickstart's: one per scheme) × REPLICATES
# (packing and cement seed K = 1..REPLICATES, as the sweeps) and the pure-cement disc, each a
# D × t disc (DISC_SIZE) on its edge loaded across its diameter to failure →
# $(OUT)/brazilian/report/ (summary.csv: tensile_strength_pa = 2P/(π D t); groups.csv: its
# mean ± sd per sweep point; load_displacement.png, damage_brazilian.png). SCHEDULER=slurm
# submits it as the sweeps are (one array task per disc).
DISC_SIZE ?= 0.05:0.025
BRAZILIAN_SAMPLES ?= $(QUICK_SAMPLES)
disc_size = $(word $(1),$(subst :, ,$(DISC_SIZE)))
BRAZILIAN_RESULTS = $(foreach s,$(BRAZILIAN_SAMPLES),$(foreach k,$(seeds),$(OUT)/brazilian/$(s)/seed$(k)/result.h5)) \
                    $(OUT)/brazilian/pure-cement.h5
brazilian_RESULT_FILES = $(BRAZILIAN_RESULTS)
.PHONY: brazilian
ifneq ($(strip $(SCHEDULER)),slurm)
brazilian: $(OUT)/brazilian/report/summary.csv
	@column -s, -t < $< | cut -c1-200
endif

$(OUT)/brazilian/%/sample.h5: $(sample_packing) $(CALIBRATIONS)
	@mkdir -p $(@D)
	$(call cement_sample,--test brazilian --diameter $(call disc_size,1) --thickness $(call disc_size,2) --platens $(PLATENS))

$(OUT)/brazilian/%/result.h5: $(OUT)/brazilian/%/sample.h5
	$(PDSOLVE) $< -o $@ --continue --strain-rate $(STRAIN_RATE) --max-strain $(MAX_STRAIN) $(SOLVE_FLAGS) $(T) -q

# The pure-cement disc as the calibration cylinder: lattice points, rigid platens.
$(OUT)/brazilian/disc.stl:
	@mkdir -p $(@D)
	$(BIN)/rockgen --disc $(DISC_SIZE) -o $@ -q

$(OUT)/brazilian/disc.h5: $(OUT)/brazilian/disc.stl $(CEMENT_CALIBRATION)
	$(BIN)/mesh2points $< --method $(CYL_METHOD) --spacing $(CYL_SPACING) --material cement \
	  --critical-stretch $(CEMENT_SC) --horizon $(HORIZON) -o $@ $(T) -q

$(OUT)/brazilian/pure-cement-sample.h5: $(OUT)/brazilian/disc.h5
	$(BIN)/cement $< --scheme none --test brazilian --platens rigid -o $@ -q

$(OUT)/brazilian/pure-cement.h5: $(OUT)/brazilian/pure-cement-sample.h5
	$(PDSOLVE) $< -o $@ --continue --strain-rate $(STRAIN_RATE) --max-strain $(MAX_STRAIN) $(T) -q

$(OUT)/brazilian/report/summary.csv: $(BRAZILIAN_RESULTS)
	$(call report,$^)

# --- triaxial compression (issue #23 item 2; docs/pdsolve.md "Triaxial compression") -------
# The CGM samples TRIAXIAL_SAMPLES (SCHEME/FRACTION/seedK, the quickstart's clogs sample by
# default; any of every scheme's, cut with rigid platens: the membrane's servo needs them) and
# the pure-cement cylinder, each at every confining pressure of PRESSURES [Pa] →
# $(OUT)/triaxial/report/ (mohr_coulomb.csv: the envelope σ₁ = σ_c' + k σ₃ fitted per sample,
# φ and c; triaxial.csv, q_strain.png, mohr_coulomb.png). Always one process: a triaxial run
# refuses MPI (RANKS is ignored). SCHEDULER=slurm submits it as the sweeps (one array task per
# sample and pressure).
# The CGM sample's --confining-ramp-time [s]: its servo closes σ₁'s error in 2 transit times of
# the rock times E_rock/E_sample, about 10-20 of them, so the 20-transit default (0.45 ms at
# H 0.1 m) is too short; 5 ms is an estimate, not measured at this size (docs/pdsolve.md).
PRESSURES        ?= 0 1e6 2e6 4e6
TRIAXIAL_SAMPLES ?= clogs/0.265/seed1
TRIAXIAL_RAMP    ?= 0.005
TRIAXIAL_SOLVE = $(BIN)/pdsolve --surface-correction $(SURFACE_CORRECTION) --continue --strain-rate $(STRAIN_RATE) \
  --max-strain $(MAX_STRAIN) $(T) -q
TRIAXIAL_RESULTS = $(foreach p,$(PRESSURES),$(foreach s,$(TRIAXIAL_SAMPLES),$(OUT)/triaxial/$(s)/p$(p).h5) \
                     $(OUT)/triaxial/pure-cement/p$(p).h5)
triaxial_RESULT_FILES = $(TRIAXIAL_RESULTS)
.PHONY: triaxial
ifneq ($(strip $(SCHEDULER)),slurm)
triaxial: $(OUT)/triaxial/report/summary.csv
	@column -s, -t < $(<D)/mohr_coulomb.csv
endif

$(OUT)/triaxial/%/sample.h5: $(sample_packing) $(CALIBRATIONS)
	@mkdir -p $(@D)
	$(call cement_sample,--diameter $(DIAMETER) --height $(HEIGHT) --platens rigid)

# One pattern rule per sample (the pressure is the stem).
define triaxial_sample_rule
$(OUT)/triaxial/$(1)/p%.h5: $(OUT)/triaxial/$(1)/sample.h5
	$$(TRIAXIAL_SOLVE) $$< -o $$@ --confining-pressure $$* --confining-ramp-time $$(TRIAXIAL_RAMP) $$(SOLVE_FLAGS)
endef
$(foreach s,$(TRIAXIAL_SAMPLES),$(eval $(call triaxial_sample_rule,$(s))))

$(OUT)/triaxial/pure-cement/p%.h5: $(OUT)/cylinder/sample.h5
	@mkdir -p $(@D)
	$(TRIAXIAL_SOLVE) $< -o $@ --confining-pressure $*

$(OUT)/triaxial/report/summary.csv: $(TRIAXIAL_RESULTS)
	$(call report,$^)

# --- keep what the chains make ------------------------------------------------------------
# A file that only a pattern rule names (the sample.h5 beside each result, the packing it is
# cut from, a calibration made here) is intermediate, and make deletes an intermediate it made
# at the end of the run. Listed as .SECONDARY's prerequisites they are kept, and are still not
# remade while what they lead to is up to date. Every sample of every sweep is listed,
# whichever goal runs. Not a bare `.SECONDARY:`: in GNU make 4.3 (no .NOTINTERMEDIATE) that
# makes every target intermediate, the results too, and a missing intermediate does not count
# against a report newer than the results it has — a larger REPLICATES or a new seed in
# TRIAXIAL_SAMPLES made nothing (found 2026-12-24). Nor `.PRECIOUS: %.h5`: it matches only rules
# whose target pattern is literally %.h5 (the samples were deleted), and a precious file is
# still intermediate. The results (named by the reports) and the targets of explicit rules
# (particles, the cylinders' and the discs' steps) are never intermediate: make remakes them
# when they are missing and never deletes them (tests/cli/pipeline_replicates.sh).
chain_samples  = $(patsubst %/result.h5,%/sample.h5,$(filter %/result.h5,$(1)))
chain_seeds    = $(sort $(seeds) $(PACKING_SEED) $(CONV_PACKING) \
                   $(patsubst seed%,%,$(foreach s,$(TRIAXIAL_SAMPLES),$(call stem_word,$(s),3))))
CHAIN_FILES = $(call chain_samples,$(SCHEME1_RESULTS) $(SCHEME2_RESULTS) $(SCHEME3_RESULTS) $(quick_results) \
                $(QUICK_SWEEP_RESULTS) $(BRAZILIAN_RESULTS)) \
              $(foreach s,$(TRIAXIAL_SAMPLES),$(OUT)/triaxial/$(s)/sample.h5) \
              $(foreach k,$(chain_seeds),$(PACKINGS_DIR)/seed$(k)/packing.h5) \
              $(CALIBRATIONS)
.SECONDARY: $(CHAIN_FILES)
