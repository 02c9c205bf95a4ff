# hillwalk — plain GNU Make.  `make` builds, `make test` runs every test, `make run` runs the main job,
# `make bench` runs the benchmarks, `make asan` builds and tests with the sanitizers, `make deps`
# installs the Debian packages.  Every module folder is one static library built from its *.c files;
# every test/test_*.c is one cmocka binary; every bench/bench_*.c is one benchmark binary.

MODULES   := core muscle contact control model nsga2 apps
BUILD     ?= build
CC        ?= cc
WERROR    ?=
SANITIZE  ?=

# SUNDIALS 6 on Debian ships no .pc files: libraries are named here; the rest via pkg-config.
SUNDIALS_LIBS := -lsundials_cvode -lsundials_nvecserial -lsundials_sunlinsolklu \
                 -lsundials_sunlinsoldense -lsundials_sunmatrixsparse -lsundials_sunmatrixdense -lklu
PKGS          := yaml-0.1 nlopt
PKG_CFLAGS    := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS      := $(shell pkg-config --libs $(PKGS) 2>/dev/null)
CMOCKA_LIBS   := $(shell pkg-config --libs cmocka 2>/dev/null || echo -lcmocka)

WARN     := -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wvla \
            -Wdouble-promotion $(if $(WERROR),-Werror)
OPT      ?= -O3 -g
CPPFLAGS += -I. -I/usr/include/suitesparse -D_POSIX_C_SOURCE=200809L $(PKG_CFLAGS)
CFLAGS   += -std=c11 $(OPT) $(WARN) -ffp-contract=off -fno-fast-math $(SANITIZE) -MMD -MP
LDLIBS   += $(PKG_LIBS) $(SUNDIALS_LIBS) -lm -lpthread
LDFLAGS  += $(SANITIZE)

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

.SECONDARY:
.PHONY: all deps check-deps test run bench asan clean check-quality
.DEFAULT_GOAL := all

all: $(HILLWALK) $(TEST_BINS) $(BENCH_BINS)

# ---- dependencies ---------------------------------------------------------------------------
deps:
	@scripts/deps.sh install

check-deps:
	@scripts/deps.sh check || scripts/deps.sh install

# ---- libraries and programs -----------------------------------------------------------------
$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

define module_rule
$(BUILD)/lib$(1).a: $(call lib_objs,$(1))
	@mkdir -p $$(dir $$@)
	@rm -f $$@
	$$(if $$^,ar rcs $$@ $$^,ar rcs $$@)
endef
$(foreach m,$(MODULES),$(eval $(call module_rule,$(m))))

$(HILLWALK): $(BUILD)/apps/main.o $(LIBS)
	$(CC) $(LDFLAGS) -o $@ $< $(LINKLIBS) $(LDLIBS)

$(BUILD)/test/%: $(BUILD)/test/%.o $(TEST_UTIL) $(LIBS)
	$(CC) $(LDFLAGS) -o $@ $< $(TEST_UTIL) $(LINKLIBS) $(LDLIBS) $(CMOCKA_LIBS)

$(BUILD)/bench/%: $(BUILD)/bench/%.o $(LIBS)
	$(CC) $(LDFLAGS) -o $@ $< $(LINKLIBS) $(LDLIBS)

# ---- jobs -----------------------------------------------------------------------------------
# The main job: a walking simulation with the shipped parameters; report in out/run/.
RUN_ARGS ?= simulate --out out/run
run: check-deps
	@$(MAKE) --no-print-directory $(HILLWALK)
	$(HILLWALK) $(RUN_ARGS)

# Every test binary runs (none stops the others); scripts/runtests.sh prints the summary and fails
# if any binary failed.
test: check-deps
	@$(MAKE) --no-print-directory $(HILLWALK) $(TEST_BINS)
	@HILLWALK=$(HILLWALK) scripts/runtests.sh $(TEST_BINS)

check-quality: check-deps
	@$(MAKE) --no-print-directory $(TEST_BINS)
	@HILLWALK_QUALITY=full HILLWALK=$(HILLWALK) scripts/runtests.sh $(filter %test_nsga2_quality,$(TEST_BINS))

bench: check-deps
	@$(MAKE) --no-print-directory $(HILLWALK) $(BENCH_BINS)
	@for b in $(BENCH_BINS); do echo "== $$b"; $$b || exit 1; done

asan: check-deps
	@$(MAKE) --no-print-directory BUILD=build-asan OPT="-O1 -g" \
	    SANITIZE="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" test

clean:
	rm -rf build build-asan

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
