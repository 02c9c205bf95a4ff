# hillwalk — plain GNU Make.  `make` builds, `make test` runs every test, `make run` runs the main job,
# `make bench` runs the benchmarks, `make asan` builds and tests with the sanitizers, `make
# check-layers` checks the module layering, `make deps` installs the Debian packages, `make install
# PREFIX=...` installs the program, the data, the engine's headers and libraries with hillwalk.pc,
# `make check-install` tests that installation from another folder, `make fuzz` runs the libFuzzer
# harnesses of test/fuzz/ for FUZZ_SECONDS each.  Every module
# folder is one static library built from its *.c files; every test/test_*.c is one cmocka binary;
# every bench/bench_*.c is one benchmark binary.

MODULES   := prosthesis core muscle contact control model gait study report nsga2 dds apps
BUILD     ?= build
CC        ?= cc
WERROR    ?=
SANITIZE  ?=
VERSION   := 0.9.0
PREFIX    ?= /usr/local
# The git revision compiled into the program (core/build.c): "unknown" outside a git checkout (a
# tarball); "-dirty" when the work tree differs from HEAD.
GIT_REV   := $(shell test -e .git && git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
ifneq ($(GIT_REV),unknown)
GIT_REV   := $(GIT_REV)$(shell git diff --quiet HEAD -- 2>/dev/null || echo -dirty)
endif

# SUNDIALS 6 on Debian ships no .pc files: libraries are named here; the rest via pkg-config.
SUNDIALS_LIBS := -lsundials_cvode -lsundials_nvecserial -lsundials_sunlinsolklu \
                 -lsundials_sunlinsoldense -lsundials_sunmatrixsparse -lsundials_sunmatrixdense -lklu
PKGS          := yaml-0.1 nlopt
PKG_CFLAGS    := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
# NLopt is not linked: study/clamped_fit.c loads it (dlopen) when a fit runs a local search.
PKG_LIBS      := $(shell pkg-config --libs yaml-0.1 2>/dev/null)
# The programs link SUNDIALS, KLU (with its orderings) and libyaml from their static archives when
# the system has them all: a program then loads 3 shared libraries at start instead of 13, about
# 2 ms less for every command (docs/RESULTS.md).  STATIC_DEPS=0 links the shared libraries.
DEP_ARCHIVES  := libsundials_cvode libsundials_nvecserial libsundials_sunlinsolklu libsundials_sunlinsoldense \
                 libsundials_sunmatrixsparse libsundials_sunmatrixdense libklu libamd libcolamd libbtf \
                 libsuitesparseconfig libyaml
STATIC_DEPS   ?= $(if $(strip $(foreach a,$(DEP_ARCHIVES),$(if $(filter /%,$(shell $(CC) \
                 -print-file-name=$(a).a 2>/dev/null)),,$(a)))),0,1)
CMOCKA_LIBS   := $(shell pkg-config --libs cmocka 2>/dev/null || echo -lcmocka)
# Cyclone DDS: only dds/ includes its headers; its types come from dds/*.idl through idlc.
DDS_CFLAGS    := $(shell pkg-config --cflags CycloneDDS 2>/dev/null)
DDS_LIBS      := $(shell pkg-config --libs CycloneDDS 2>/dev/null || echo -lddsc)
# libmicrohttpd: the monitor's web page (dds/http.c only)
HTTP_LIBS     := $(shell pkg-config --libs libmicrohttpd 2>/dev/null || echo -lmicrohttpd)
IDLC          ?= idlc

WARN     := -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wvla \
            -Wdouble-promotion $(if $(WERROR),-Werror)
OPT      ?= -O3 -g
CPPFLAGS += -I. -I/usr/include/suitesparse -D_POSIX_C_SOURCE=200809L $(PKG_CFLAGS)
CFLAGS   += -std=c11 $(OPT) $(WARN) -ffp-contract=off -fno-fast-math $(SANITIZE) -MMD -MP
ifeq ($(STATIC_DEPS),1)
DEP_LIBS := -Wl,-Bstatic $(PKG_LIBS) $(SUNDIALS_LIBS) -lamd -lcolamd -lbtf -lsuitesparseconfig -Wl,-Bdynamic
else
DEP_LIBS := $(PKG_LIBS) $(SUNDIALS_LIBS)
endif
LDLIBS   += $(DEP_LIBS) $(DDS_LIBS) $(HTTP_LIBS) -lm -lpthread
LDFLAGS  += $(SANITIZE)
# build/hillwalk (without DDS) is linked statically, as a static PIE, when its libraries all have
# static archives (STATIC_DEPS) with the C library's, and no sanitizer is on: it then starts without
# the dynamic loader (no libc and libm to map and relocate: docs/RESULTS.md, NSGA-II).  Its `fit`
# runs in hillwalk-dds (apps/nodds/handover.c), which loads NLopt.  STATIC_EXE=0 links it
# dynamically (the same hand-over).
STATIC_EXE    ?= $(if $(SANITIZE),0,$(if $(filter 1,$(STATIC_DEPS)),$(if $(filter /%,$(shell $(CC) \
                 -print-file-name=libc.a 2>/dev/null)),1,0),0))
ifeq ($(STATIC_EXE),1)
HILLWALK_LDFLAGS := -static-pie
LDLIBS_NODDS := $(PKG_LIBS) $(SUNDIALS_LIBS) -lamd -lcolamd -lbtf -lsuitesparseconfig -lm -lpthread
else
HILLWALK_LDFLAGS :=
LDLIBS_NODDS := $(DEP_LIBS) -lm -lpthread
endif

# Link-time optimisation of the programs that walk: hillwalk, hillwalk-dds and the walk benchmarks
# (LTO_BENCH) are linked with GCC's -flto, which inlines across modules (bit-identical results: no
# option here lets GCC reassociate or contract; docs/RESULTS.md, Speed, has the gain).  The
# objects are "fat" (IR beside the machine code), so the tests and the installed libraries link
# them as usual; test_walker pins the plain link and `hillwalk verify` (test_cli_help) the LTO one.
# LTO= turns it off (the asan and fuzz builds do; a compiler that is not GCC gets it off).
CC_IS_GCC := $(shell $(CC) --version 2>/dev/null | grep -qi 'free software foundation' && echo 1)
LTO      ?= $(if $(CC_IS_GCC),-flto=auto -ffat-lto-objects)
LTO_BENCH := bench_driver bench_endo_walk bench_walk bench_throughput bench_nsga2_cmd
CFLAGS   += $(LTO)
# the link of an LTO program compiles again: it gets the compile flags (not the dependency ones);
# every other link says -fno-lto (GCC would otherwise optimise any link of objects with IR)
LTO_LINK  = $(if $(LTO),$(filter-out -MMD -MP,$(CFLAGS)))
LTO_OFF   = $(if $(LTO),-fno-lto)

# ARCH=native (or another -march value) builds for that processor, without FMA: GCC 12's SLP
# vectoriser emits fused multiply-adds (vfmaddsub) even under -ffp-contract=off, which changes the
# walk's bits.  -mno-fma removes them, and -mno-avx512f the AVX-512 forms, which -mno-fma leaves
# (with both the walk's hashes are the portable build's).
ARCH     ?=
CFLAGS   += $(if $(ARCH),-march=$(ARCH) -mno-fma -mno-avx512f)

# PGO=1: profile-guided optimisation (GCC).  An instrumented build in $(BUILD)/pgo-gen walks the
# training set (PGO_TRAIN: the GH2010 walk and the Endo walker's optimum, 20 s each, through
# bench_driver) and writes its profile to $(BUILD)/pgo-data; every object is then compiled with
# -fprofile-use.  The profile only moves, unrolls and inlines code, so the results stay
# bit-identical (the same pins as without it).  Any change of a source file trains again (GCC
# refuses a stale profile), which doubles the compile time of every rebuild: off by default.
PGO      ?=
PGO_DATA := $(abspath $(BUILD))/pgo-data
PGO_GEN  := $(BUILD)/pgo-gen
PGO_TRAIN = BENCH_DRIVER_UNPROFILED=1 $(PGO_GEN)/bench/bench_driver data/models/gh2010.yaml 1 && \
            BENCH_DRIVER_UNPROFILED=1 BENCH_DRIVER_PARAMS=data/params/endo2012_p1_optimal.yaml \
            $(PGO_GEN)/bench/bench_driver data/models/endo2012_walker.yaml 1
PGO_FLAGS ?= $(if $(filter 1,$(PGO)),-fprofile-use=$(PGO_DATA) -fprofile-prefix-path=$(abspath $(BUILD)) \
             -fprofile-partial-training -Wno-missing-profile)
CFLAGS   += $(PGO_FLAGS)
LDFLAGS  += $(PGO_FLAGS)

lib_srcs  = $(filter-out apps/main.c,$(wildcard $(1)/*.c))
lib_objs  = $(patsubst %.c,$(BUILD)/%.o,$(call lib_srcs,$(1)))
LIBS      := $(foreach m,$(MODULES),$(BUILD)/lib$(m).a)
LINKLIBS  := -Wl,--start-group $(LIBS) -Wl,--end-group

TEST_SRCS  := $(wildcard test/test_*.c)
TEST_BINS  := $(patsubst test/%.c,$(BUILD)/test/%,$(TEST_SRCS))
TEST_UTIL  := $(patsubst %.c,$(BUILD)/%.o,$(wildcard test/util_*.c))
BENCH_SRCS := $(wildcard bench/bench_*.c)
BENCH_BINS := $(patsubst bench/%.c,$(BUILD)/bench/%,$(BENCH_SRCS))
HILLWALK   := $(BUILD)/hillwalk
# hillwalk is linked without dds/ and its libraries (a start without the DDS stack's dynamic
# linking) and hands the command lines that need DDS to hillwalk-dds beside it (apps/main.c).
HILLWALK_DDS := $(BUILD)/hillwalk-dds
NODDS_OBJS := $(patsubst %.c,$(BUILD)/%.o,$(wildcard apps/nodds/*.c))
NODDS_LIBS := -Wl,--start-group $(filter-out $(BUILD)/libdds.a,$(LIBS)) -Wl,--end-group

.SECONDARY:
.PHONY: all deps check-deps test run bench asan clean check-quality check-layers install \
        check-install fuzz FORCE
.DEFAULT_GOAL := all

all: $(HILLWALK) $(HILLWALK_DDS) $(TEST_BINS) $(BENCH_BINS)

# ---- dependencies ---------------------------------------------------------------------------
deps:
	@scripts/deps.sh install

check-deps:
	@scripts/deps.sh check || scripts/deps.sh install

# ---- libraries and programs -----------------------------------------------------------------
# every object depends on the compile flags (a stamp rewritten only when they change), so a build
# with other OPT, LTO, ARCH or PGO settings into the same folder recompiles
$(BUILD)/cflags: FORCE
	@mkdir -p $(BUILD)
	@echo '$(CC) $(CPPFLAGS) $(CFLAGS)' | cmp -s - $@ || echo '$(CC) $(CPPFLAGS) $(CFLAGS)' > $@

$(BUILD)/%.o: %.c $(BUILD)/cflags $(if $(filter 1,$(PGO)),$(PGO_DATA)/trained)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

# the training (PGO=1, above): the instrumented build without LTO (the profile is read per
# object), its profile written from scratch
PGO_SRCS := $(wildcard $(foreach m,$(MODULES),$(m)/*.c $(m)/*.h) bench/bench_driver.c) \
            data/models/gh2010.yaml data/models/endo2012_walker.yaml data/params/endo2012_p1_optimal.yaml
$(PGO_DATA)/trained: $(PGO_SRCS)
	rm -rf $(PGO_DATA)
	+$(MAKE) --no-print-directory BUILD=$(PGO_GEN) PGO= LTO= \
	    PGO_FLAGS="-fprofile-generate=$(PGO_DATA) -fprofile-prefix-path=$(abspath $(PGO_GEN)) -fprofile-update=single" \
	    $(PGO_GEN)/bench/bench_driver
	$(PGO_TRAIN) >$(PGO_GEN)/train.log
	touch $@

define module_rule
$(BUILD)/lib$(1).a: $(call lib_objs,$(1))
	@mkdir -p $$(dir $$@)
	@rm -f $$@
	$$(if $$^,ar rcs $$@ $$^,ar rcs $$@)
endef
$(foreach m,$(MODULES),$(eval $(call module_rule,$(m))))

# dds/: the IDL types are generated by idlc into $(DDS_GEN) (never into the source tree) and
# compiled into libdds.a with the module's own objects.
DDS_GEN  := $(BUILD)/dds/gen
DDS_IDL  := $(wildcard dds/*.idl)
DDS_GENO := $(patsubst dds/%.idl,$(DDS_GEN)/%.o,$(DDS_IDL))
$(DDS_GEN)/%.c $(DDS_GEN)/%.h: dds/%.idl
	@mkdir -p $(DDS_GEN)
	$(IDLC) -o $(DDS_GEN) $<
$(DDS_GEN)/%.o: $(DDS_GEN)/%.c
	$(CC) $(CPPFLAGS) $(DDS_CFLAGS) -std=c11 $(OPT) $(SANITIZE) -MMD -MP -c $< -o $@
$(call lib_objs,dds): CPPFLAGS += -I$(DDS_GEN) $(DDS_CFLAGS)
$(call lib_objs,dds): | $(patsubst %.o,%.h,$(DDS_GENO))
# the ROS 2 test subscribes with the types generated from dds/ros2_msgs.idl
$(BUILD)/test/test_dds_ros2.o: CPPFLAGS += -I$(DDS_GEN) $(DDS_CFLAGS)
$(BUILD)/test/test_dds_ros2.o: | $(DDS_GEN)/ros2_msgs.h
$(BUILD)/libdds.a: $(DDS_GENO)

# core/build.c gets the version, git revision and flags; it is recompiled when one of them changes
# (the stamp file is rewritten only then).
BUILD_ID := $(VERSION) $(GIT_REV) $(strip $(filter-out -MMD -MP,$(CFLAGS)))
$(BUILD)/build-id: FORCE
	@mkdir -p $(BUILD)
	@echo '$(BUILD_ID)' | cmp -s - $@ || echo '$(BUILD_ID)' > $@
$(BUILD)/core/build.o: $(BUILD)/build-id
$(BUILD)/core/build.o: CPPFLAGS += -DHW_VERSION='"$(VERSION)"' -DHW_GIT_REV='"$(GIT_REV)"' \
    -DHW_BUILD_CFLAGS='"$(strip $(filter-out -MMD -MP,$(CFLAGS)))"'
$(BUILD)/apps/util.o: CPPFLAGS += -DHW_DATADIR='"$(PREFIX)/share/hillwalk"'

$(HILLWALK_DDS): $(BUILD)/apps/main.o $(LIBS)
	+$(CC) $(LTO_LINK) $(LDFLAGS) -o $@ $< $(LINKLIBS) $(LDLIBS)

$(BUILD)/apps/main_nodds.o: apps/main.c $(BUILD)/cflags $(if $(filter 1,$(PGO)),$(PGO_DATA)/trained)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) -DHW_DDS_EXEC $(CFLAGS) -c $< -o $@

# the link of hillwalk is redone when its mode changes (STATIC_EXE)
$(BUILD)/hillwalk-link: FORCE
	@mkdir -p $(BUILD)
	@echo '$(HILLWALK_LDFLAGS) $(LDLIBS_NODDS)' | cmp -s - $@ || echo '$(HILLWALK_LDFLAGS) $(LDLIBS_NODDS)' > $@

$(HILLWALK): $(BUILD)/apps/main_nodds.o $(NODDS_OBJS) $(filter-out $(BUILD)/libdds.a,$(LIBS)) $(BUILD)/hillwalk-link \
    | $(HILLWALK_DDS)
	+$(CC) $(LTO_LINK) $(LDFLAGS) $(HILLWALK_LDFLAGS) -o $@ $< $(NODDS_OBJS) $(NODDS_LIBS) $(LDLIBS_NODDS)

$(BUILD)/test/%: $(BUILD)/test/%.o $(TEST_UTIL) $(LIBS)
	$(CC) $(LTO_OFF) $(LDFLAGS) -o $@ $< $(TEST_UTIL) $(LINKLIBS) $(LDLIBS) $(CMOCKA_LIBS)

$(BUILD)/bench/%: $(BUILD)/bench/%.o $(LIBS)
	+$(CC) $(if $(filter $(LTO_BENCH),$(notdir $@)),$(LTO_LINK),$(LTO_OFF)) $(LDFLAGS) -o $@ $< $(LINKLIBS) $(LDLIBS)

# ---- jobs -----------------------------------------------------------------------------------
# The main job: the GH2010 walk with the shipped parameters (report in out/run/), then the thesis's
# Chapter 3 walker with the shipped participant-1 optimum (out/run/endo2012/, its Chapter 3 tables
# and figures), each report showing the other's headline beside its own.  RUN_CH3=0: GH2010 alone.
RUN_ARGS ?= simulate --out out/run
RUN_CH3 ?= 1
CH3_ARGS ?= simulate --model data/models/endo2012_walker.yaml \
            --params data/params/endo2012_p1_optimal.yaml --ch3 --out out/run/endo2012
run: check-deps
	@$(MAKE) --no-print-directory $(HILLWALK)
	$(HILLWALK) $(RUN_ARGS)
	@if [ "$(RUN_CH3)" != 0 ]; then \
	    echo "$(HILLWALK) $(CH3_ARGS)" && $(HILLWALK) $(CH3_ARGS) && \
	    $(HILLWALK) report out/run/endo2012 --beside out/run --beside-name GH2010 && \
	    $(HILLWALK) report out/run --beside out/run/endo2012 --beside-name "Endo 2012 walker"; fi

# Every test binary runs (none stops the others); scripts/runtests.sh prints the summary and fails
# if any binary failed.
test: check-deps
	@$(MAKE) --no-print-directory $(HILLWALK) $(TEST_BINS)
	@HILLWALK=$(HILLWALK) scripts/runtests.sh $(TEST_BINS)

# Includes follow the module order (core <- muscle/contact/control <- model <- gait <- study <- report
# <- apps; nsga2 without physics), third-party headers stay behind their wrappers, and the nsga2
# tests link without SUNDIALS (scripts/check-layers.sh says which file and line break a rule).
check-layers: check-deps
	@BUILD=$(BUILD) CC=$(CC) scripts/check-layers.sh

check-quality: check-deps
	@$(MAKE) --no-print-directory $(TEST_BINS)
	@HILLWALK_QUALITY=full HILLWALK=$(HILLWALK) scripts/runtests.sh $(filter %test_nsga2_quality,$(TEST_BINS))

bench: check-deps
	@$(MAKE) --no-print-directory $(HILLWALK) $(BENCH_BINS)
	@for b in $(BENCH_BINS); do echo "== $$b"; $$b || exit 1; done

asan: check-deps
	@$(MAKE) --no-print-directory BUILD=build-asan OPT="-O1 -g" LTO= \
	    SANITIZE="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" test

# ---- installation ---------------------------------------------------------------------------
# The engine (every module but apps and dds) as libhillwalk_<module>.a (machine code only: the LTO
# IR is removed, so another program's link neither runs LTO nor depends on this GCC's version), its
# public headers under include/hillwalk/<module>/ (private *_internal.h are not installed), the data under
# share/hillwalk (found there by the installed program: apps/util.c hw_data_path), and hillwalk.pc:
#   cc prog.c $$(pkg-config --cflags --libs hillwalk)
ENGINE := prosthesis core muscle contact control model gait study report nsga2
install: $(HILLWALK) $(HILLWALK_DDS) $(foreach m,$(ENGINE),$(BUILD)/lib$(m).a)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig \
	    $(DESTDIR)$(PREFIX)/include/hillwalk $(DESTDIR)$(PREFIX)/share/hillwalk
	install -m 755 $(HILLWALK) $(DESTDIR)$(PREFIX)/bin/hillwalk
	install -m 755 $(HILLWALK_DDS) $(DESTDIR)$(PREFIX)/bin/hillwalk-dds
	for m in $(ENGINE); do \
	    install -m 644 $(BUILD)/lib$$m.a $(DESTDIR)$(PREFIX)/lib/libhillwalk_$$m.a || exit 1; \
	    $(if $(LTO),objcopy -R '.gnu.lto_*' -R '.gnu.debuglto_*' $(DESTDIR)$(PREFIX)/lib/libhillwalk_$$m.a || exit 1;) \
	    install -d $(DESTDIR)$(PREFIX)/include/hillwalk/$$m || exit 1; \
	    for h in $$m/*.h; do case $$h in *_internal.h) ;; \
	        *) install -m 644 $$h $(DESTDIR)$(PREFIX)/include/hillwalk/$$m/ || exit 1 ;; esac; done; \
	done
	cp -R data/. $(DESTDIR)$(PREFIX)/share/hillwalk/
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(VERSION)|' \
	    -e 's|@LIBS@|$(foreach m,report study gait model control contact muscle core prosthesis nsga2,-lhillwalk_$(m))|' \
	    -e 's|@SUNDIALS_LIBS@|$(SUNDIALS_LIBS)|' scripts/hillwalk.pc.in \
	    > $(DESTDIR)$(PREFIX)/lib/pkgconfig/hillwalk.pc

# Install into a temporary prefix, build and run a small C program against it with pkg-config, and
# run the installed program from another folder (scripts/test-install.sh).
check-install: check-deps
	@$(MAKE) --no-print-directory $(HILLWALK)
	@MAKE="$(MAKE)" BUILD=$(BUILD) scripts/test-install.sh

# ---- fuzzing --------------------------------------------------------------------------------
# libFuzzer harnesses (test/fuzz/fuzz_*.c) built with clang, ASan and UBSan into build-fuzz/; each
# runs FUZZ_SECONDS on a copy of its seed corpus test/fuzz/corpus/<name>/ (new inputs found stay in
# build-fuzz/, not in the repository).  A crash, a leak or a timeout fails the target.
FUZZ_SECONDS ?= 60
FUZZ_CC      ?= clang
FUZZ_SRCS    := $(wildcard test/fuzz/fuzz_*.c)
FUZZ_NAMES   := $(patsubst test/fuzz/fuzz_%.c,%,$(FUZZ_SRCS))
FUZZ_MODS    := core muscle contact control model gait prosthesis
fuzz: check-deps
	@$(MAKE) --no-print-directory BUILD=build-fuzz CC=$(FUZZ_CC) WERROR= OPT="-O1 -g" LTO= \
	    SANITIZE="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" \
	    $(foreach m,$(FUZZ_MODS),build-fuzz/lib$(m).a)
	@for f in $(FUZZ_NAMES); do \
	    echo "== fuzz_$$f ($(FUZZ_SECONDS) s)"; \
	    $(FUZZ_CC) -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
	        $(CPPFLAGS) -std=c11 test/fuzz/fuzz_$$f.c -o build-fuzz/fuzz_$$f \
	        -Wl,--start-group $(foreach m,$(FUZZ_MODS),build-fuzz/lib$(m).a) -Wl,--end-group \
	        $(PKG_LIBS) $(SUNDIALS_LIBS) -lm -lpthread || exit 1; \
	    rm -rf build-fuzz/corpus-$$f; mkdir -p build-fuzz/corpus-$$f; \
	    cp test/fuzz/corpus/$$f/* build-fuzz/corpus-$$f/; \
	    (cd build-fuzz && ./fuzz_$$f -max_total_time=$(FUZZ_SECONDS) -max_len=16384 -timeout=10 \
	        -rss_limit_mb=1024 -print_final_stats=1 corpus-$$f) || exit 1; \
	done

clean:
	rm -rf build build-asan build-fuzz

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
