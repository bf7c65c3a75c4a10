# squeal: one non-recursive GNU Makefile. Out-of-tree build into build/.
#   make            build build/squeal (optimised)
#   make demo       install missing Debian packages, build, run the default study
#   make check      install missing Debian packages, check the include rules, build with
#                   sanitizers, run every test
#   make check-deps the include rules alone (scripts/check-deps.sh)
#   make bench      benchmarks (ratios against peers; not tests)
#   make fuzz       the libFuzzer harnesses of the readers (clang), FUZZ_TIME seconds each
#   make fuzz-smoke each harness FUZZ_RUNS executions on the seed corpus (part of make check)
#   WERROR=1        treat warnings as errors (CI)

CC      ?= cc
BUILD   := build
WARN    := -std=c11 -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
           -Wpointer-arith -Wformat=2 -Wno-format-nonliteral
ifeq ($(WERROR),1)
WARN    += -Werror
endif
CPPFLAGS := -D_POSIX_C_SOURCE=200809L -I. -I/usr/include/suitesparse
CFLAGS_REL := -O2 -g $(WARN)
CFLAGS_SAN := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined \
              -fno-sanitize-recover=undefined $(WARN)
LDLIBS  := -lyaml -llapacke -llapack -lblas -lsundials_arkode -lsundials_nvecserial \
           -lfftw3 -lcholmod -lsuitesparseconfig -larpack -lode -lm

# Open MPI (cli/mpi.c alone includes mpi.h): expanded when a recipe runs, after `deps` installed it
MPI_CFLAGS = $(shell pkg-config --cflags ompi-c)
MPI_LIBS   = $(shell pkg-config --libs ompi-c) -lpthread

LIB_SRC := $(wildcard core/*.c) $(wildcard lumped/*.c) $(wildcard report/*.c) \
           $(wildcard mbd/*.c) $(wildcard fe/*.c) $(wildcard bridge/*.c) $(wildcard pipeline/*.c)
# files the program writes out whole, built in as strings (scripts/embed.sh)
GEN_SRC := $(BUILD)/gen/viewer_js.c
LIB_SRC += $(GEN_SRC)
CLI_SRC := $(wildcard cli/*.c)
TEST_SRC := $(wildcard tests/test_*.c) tests/helpers.c tests/meshgen.c
HDRS    := $(wildcard */*.h)

MESHES  := $(BUILD)/meshes/knuckle_mesh.inp $(BUILD)/meshes/knuckle_coarse_mesh.inp $(BUILD)/meshes/corner_coarse.inp \
           $(BUILD)/meshes/corner_medium.inp $(BUILD)/meshes/rim_a_coarse.inp $(BUILD)/meshes/rim_b_coarse.inp \
           $(BUILD)/meshes/rim_a_medium.inp $(BUILD)/meshes/rim_b_medium.inp
GEO_LEVEL_coarse := 0
GEO_LEVEL_medium := 1
GEO_LEVEL_fine   := 2

REL_OBJ := $(patsubst %.c,$(BUILD)/rel/%.o,$(LIB_SRC) $(CLI_SRC))
SAN_LIB := $(patsubst %.c,$(BUILD)/san/%.o,$(LIB_SRC))
SAN_CLI := $(patsubst %.c,$(BUILD)/san/%.o,$(CLI_SRC))
SAN_TST := $(patsubst %.c,$(BUILD)/san/%.o,$(TEST_SRC))

.PHONY: all deps demo check check-deps test bench clean fuzz fuzz-smoke

all: $(BUILD)/squeal $(BUILD)/gmsh_post $(BUILD)/meshgen $(MESHES)

deps:
	@sh scripts/install-deps.sh

$(BUILD)/gen/viewer_js.c: report/viewer.js scripts/embed.sh
	@mkdir -p $(dir $@)
	sh scripts/embed.sh pl_viewer_js $< > $@.tmp && mv $@.tmp $@

$(BUILD)/rel/%.o: %.c $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(if $(filter cli/mpi.c,$<),$(MPI_CFLAGS)) $(CFLAGS_REL) -c $< -o $@

$(BUILD)/san/%.o: %.c $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(if $(filter cli/mpi.c,$<),$(MPI_CFLAGS)) $(CFLAGS_SAN) -c $< -o $@

$(BUILD)/squeal: $(REL_OBJ)
	$(CC) $(CFLAGS_REL) $^ -o $@ $(LDLIBS) $(MPI_LIBS)

$(BUILD)/san/squeal: $(SAN_LIB) $(SAN_CLI)
	$(CC) $(CFLAGS_SAN) $^ -o $@ $(LDLIBS) $(MPI_LIBS)

$(BUILD)/san/squeal_tests: $(SAN_LIB) $(SAN_TST)
	$(CC) $(CFLAGS_SAN) $^ -o $@ $(LDLIBS) -lcriterion

$(BUILD)/meshgen: bench/meshgen_main.c tests/meshgen.c tests/meshgen.h
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS_REL) bench/meshgen_main.c tests/meshgen.c -o $@ -lm

$(BUILD)/bench_ritz: bench/ritz_main.c $(filter-out $(BUILD)/rel/cli/%,$(REL_OBJ))
	$(CC) $(CPPFLAGS) $(CFLAGS_REL) $^ -o $@ $(LDLIBS)

$(BUILD)/bench_yaml: bench/yaml_main.c $(filter $(BUILD)/rel/core/%,$(REL_OBJ))
	$(CC) $(CPPFLAGS) $(CFLAGS_REL) $^ -o $@ $(LDLIBS)

# meshes from Gmsh recipes (.geo), made at build time; the knuckle alone also at the coarse
# corner's size (corner.geo's h of level 0)
$(BUILD)/meshes/knuckle_coarse_mesh.inp: data/meshes/knuckle.geo data/meshes/knuckle_body.geo
	@mkdir -p $(dir $@)
	gmsh -3 $< -setnumber h_knuckle 0.016 -format inp -o $@ > $@.log 2>&1 || (cat $@.log; exit 1)
$(BUILD)/meshes/%_mesh.inp: data/meshes/%.geo data/meshes/knuckle_body.geo
	@mkdir -p $(dir $@)
	gmsh -3 $< -format inp -o $@ > $@.log 2>&1 || (cat $@.log; exit 1)

# the brake corner per mesh level: Gmsh, then solids + element-face surfaces (gmsh_post);
# the fine level is made on demand (make $(BUILD)/meshes/corner_fine.inp, or make bench)
$(BUILD)/gmsh_post: scripts/gmsh_post.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS_REL) $< -o $@

$(BUILD)/san/gmsh_post: scripts/gmsh_post.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS_SAN) $< -o $@

$(BUILD)/meshes/corner_%.inp: data/meshes/corner.geo data/meshes/knuckle_body.geo $(BUILD)/gmsh_post
	@mkdir -p $(dir $@)
	gmsh -3 $< -setnumber level $(GEO_LEVEL_$*) -setstring refout $(abspath $(BUILD))/meshes/corner_$*_ref.inp \
	    -format inp -o $(BUILD)/meshes/corner_$*_gmsh.inp \
	    > $@.log 2>&1 || (cat $@.log; exit 1)
	$(BUILD)/gmsh_post $(BUILD)/meshes/corner_$*_gmsh.inp $@
	@rm -f $(BUILD)/meshes/corner_$*_gmsh.inp

# the road wheel (data/meshes/rim.geo) per design and mesh level: rim_<design>_<level>.inp; the
# designs are seed 002's two layouts, rim A (5 broad spokes, the recipe's defaults) and rim B
# (20 slim spokes); coarse and medium are made by `make`, fine on demand
RIM_DESIGN_a :=
RIM_DESIGN_b := -setnumber n_spokes 20 -setnumber spoke_w 0.012 -setnumber spoke_t 0.016
$(BUILD)/meshes/rim_%.inp: data/meshes/rim.geo $(BUILD)/gmsh_post
	@mkdir -p $(dir $@)
	gmsh -3 $< -setnumber level $(GEO_LEVEL_$(word 2,$(subst _, ,$*))) $(RIM_DESIGN_$(word 1,$(subst _, ,$*))) \
	    -format inp -o $(BUILD)/meshes/rim_$*_gmsh.inp > $@.log 2>&1 || (cat $@.log; exit 1)
	$(BUILD)/gmsh_post $(BUILD)/meshes/rim_$*_gmsh.inp $@
	@rm -f $(BUILD)/meshes/rim_$*_gmsh.inp

DEMO_OUT := $(BUILD)/demo
NPROC   := $(shell nproc 2>/dev/null || echo 1)
# the default pipeline on the coarse corner (151 modes below 16 kHz), all cores; the medium
# (default) and fine studies: see README.md
demo: deps $(BUILD)/squeal $(BUILD)/gmsh_post $(MESHES)
	$(BUILD)/squeal run vehicle_configs/compact_ehps.yaml --out $(DEMO_OUT) --jobs $(NPROC) \
	    --set pipeline.corner_level=coarse --set corner.cea.modes=170
	@echo
	@echo "Report: $(DEMO_OUT)/report.html (tables report_cases.csv, report_unstable.csv; all results report.json; per case cases/NAME/)"
	@echo "Compare two cases: $(BUILD)/squeal compare $(DEMO_OUT) straight right_480_measured"

# two test jobs, one BLAS thread each: with two jobs of two OpenBLAS threads on two cores the
# threads spin in sched_yield (perf on a coarse-corner run beside another job: 30 % of its time)
test: $(BUILD)/san/squeal $(BUILD)/san/squeal_tests $(BUILD)/san/gmsh_post $(BUILD)/meshgen $(MESHES)
	SQUEAL_BIN=$(BUILD)/san/squeal SQUEAL_TMP=$(BUILD)/san/tmp OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 \
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	$(BUILD)/san/squeal_tests --jobs 2

# the layout's include rules (which folder may include which): scripts/check-deps.sh
check-deps:
	@sh scripts/check-deps.sh .

check: deps
	$(MAKE) check-deps
	$(MAKE) -j$(NPROC) test
	$(MAKE) -j$(NPROC) fuzz-smoke

# ---- fuzzing (tests/fuzz/README.md): libFuzzer harnesses of every reader, clang only ---------
FUZZ_CC   ?= clang
FUZZERS   := config inp bridge condensed set suspension tyre
FUZZ_RUNS ?= 10000
FUZZ_TIME ?= 600
CFLAGS_FUZZ := -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined \
               -fno-sanitize-recover=undefined $(WARN)
FUZZ_OBJ  := $(patsubst %.c,$(BUILD)/fuzz/obj/%.o,$(LIB_SRC))
FUZZ_BIN  := $(patsubst %,$(BUILD)/fuzz/fuzz_%,$(FUZZERS))
# the seed corpora: the repository's own files of each kind, and the checked-in tests/fuzz/corpus
FUZZ_SEED_config    := $(wildcard vehicle_configs/*.yaml vehicle_configs/benchmarks/*.yaml)
FUZZ_SEED_inp       := data/meshes/knuckle.inp data/meshes/corner_model.inp
FUZZ_SEED_bridge    :=
FUZZ_SEED_condensed :=
FUZZ_SEED_set       :=
FUZZ_SEED_suspension :=
FUZZ_SEED_tyre      := $(wildcard data/tyres/*.tir)
FUZZ_ENV  := ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1

$(BUILD)/fuzz/obj/%.o: %.c $(HDRS)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(CPPFLAGS) $(CFLAGS_FUZZ) -c $< -o $@

$(BUILD)/fuzz/libsqueal.a: $(FUZZ_OBJ)
	rm -f $@
	ar rcs $@ $^

$(BUILD)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fz.h $(BUILD)/fuzz/libsqueal.a
	$(FUZZ_CC) $(CPPFLAGS) $(CFLAGS_FUZZ) -fsanitize=fuzzer $< $(BUILD)/fuzz/libsqueal.a -o $@ $(LDLIBS)

$(BUILD)/fuzz/seed/%: FORCE
	@rm -rf $@ && mkdir -p $@
	@for f in $(FUZZ_SEED_$*) tests/fuzz/corpus/$*/*; do [ -f "$$f" ] && cp "$$f" $@/; done; true

FORCE:

# each harness a fixed number of executions from a fixed seed on the seed corpus (CI)
fuzz-smoke: $(FUZZ_BIN) $(patsubst %,$(BUILD)/fuzz/seed/%,$(FUZZERS))
	@for z in $(FUZZERS); do \
	    rm -rf $(BUILD)/fuzz/smoke/$$z && mkdir -p $(BUILD)/fuzz/smoke/$$z; \
	    echo "fuzz-smoke: $$z, $(FUZZ_RUNS) executions"; \
	    $(FUZZ_ENV) $(BUILD)/fuzz/fuzz_$$z -runs=$(FUZZ_RUNS) -seed=1 -max_len=16384 \
	        -dict=tests/fuzz/$$z.dict -artifact_prefix=$(BUILD)/fuzz/smoke/$$z/ \
	        $(BUILD)/fuzz/smoke/$$z $(BUILD)/fuzz/seed/$$z > $(BUILD)/fuzz/smoke/$$z.log 2>&1 \
	        || { tail -40 $(BUILD)/fuzz/smoke/$$z.log; exit 1; }; \
	    grep -h "^Done" $(BUILD)/fuzz/smoke/$$z.log; \
	done

# longer runs: FUZZ_TIME seconds per harness, the corpus kept in build/fuzz/corpus/NAME
fuzz: deps $(FUZZ_BIN) $(patsubst %,$(BUILD)/fuzz/seed/%,$(FUZZERS))
	@for z in $(FUZZERS); do \
	    mkdir -p $(BUILD)/fuzz/corpus/$$z $(BUILD)/fuzz/artifacts; \
	    echo "fuzz: $$z for $(FUZZ_TIME) s"; \
	    $(FUZZ_ENV) $(BUILD)/fuzz/fuzz_$$z -max_total_time=$(FUZZ_TIME) -max_len=16384 -print_final_stats=1 \
	        -dict=tests/fuzz/$$z.dict -artifact_prefix=$(BUILD)/fuzz/artifacts/$$z- \
	        $(BUILD)/fuzz/corpus/$$z $(BUILD)/fuzz/seed/$$z > $(BUILD)/fuzz/$$z.log 2>&1; rc=$$?; \
	    grep -E "^(Done|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)" $(BUILD)/fuzz/$$z.log; \
	    [ $$rc -eq 0 ] || { tail -40 $(BUILD)/fuzz/$$z.log; exit 1; }; \
	done

bench: deps $(BUILD)/squeal $(BUILD)/meshgen
	sh bench/run.sh

clean:
	rm -rf $(BUILD)
