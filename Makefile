# ridgefit: plain GNU make, C11, objects out of tree under $(BUILD)/.
# `make run` and `make test` first install missing Debian packages (.ci/deps.sh), so a newcomer
# types two commands. See README.md for every target.

BUILD  ?= build
CC     ?= cc
CXX    ?= c++
PREFIX ?= /usr/local
DESTDIR ?=
OPT    ?= -O2
# The core alone at -O3: its results are bit for bit those of -O2 (-ffp-contract=off), in 5 % fewer
# instructions on the slowest corpus fits. The M4F image keeps its own flags (tests/target/check_target.sh).
CORE_OPT ?= -O3
SAN    ?=

PKGS := libmodbus libgpiod liblzf inih libmosquitto zlib jansson
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null)

WARN := -Wall -Wextra -Werror -Wshadow -Wdouble-promotion -Wconversion -Wstrict-prototypes \
        -Wmissing-prototypes -Wvla -Wformat=2 -Wundef
# -fno-math-errno lets sqrtf be one instruction and keeps the core free of libm on the target.
# -ffp-contract=off: no fused multiply-add on any target (GCC fuses by default outside ISO C modes, and
# arm64 has the instruction), so x86-64, armhf, arm64 and the M4F round every float the same way.
# -iquote .: every include names its file from the top folder ("core/fit.h", "sim/synth/synth.h").
CFLAGS_ALL = -std=c11 -iquote . $(WARN) $(OPT) $(SAN) -g -fno-math-errno -ffp-contract=off -D_DEFAULT_SOURCE -MMD -MP $(CFLAGS)
# The core is stricter still: no libc headers beyond the freestanding ones, no builtin memset loops.
CORE_CFLAGS = $(CFLAGS_ALL) $(CORE_OPT) -ffreestanding -fno-tree-loop-distribute-patterns
LDLIBS_ALL = $(PKG_LIBS) -lm -lpthread $(LDLIBS)

CORE_SRC  := $(wildcard core/*.c core/fit/*.c)
HAL_SRC   := $(wildcard hal/*.c)
BOARD_SRC := $(filter-out board/main.c,$(wildcard board/*.c))
# sim/'s rooms: three libraries (common, scanio, synth) under two programs (cli: ridgefit, rsim: ridge-sim).
SIM_COMMON_SRC := $(wildcard sim/common/*.c)
SIM_SCANIO_SRC := $(wildcard sim/scanio/*.c)
SIM_SYNTH_SRC  := $(wildcard sim/synth/*.c)
CLI_SRC   := $(wildcard sim/cli/*.c)
RSIM_SRC  := $(wildcard sim/rsim/*.c)
TEST_SRC  := $(wildcard tests/test_*.c)

obj = $(patsubst %.c,$(BUILD)/obj/%.o,$(1))
CORE_OBJ  := $(call obj,$(CORE_SRC))
HAL_OBJ   := $(call obj,$(HAL_SRC))
BOARD_OBJ := $(call obj,$(BOARD_SRC))
CLI_OBJ   := $(call obj,$(CLI_SRC))
RSIM_OBJ  := $(call obj,$(RSIM_SRC))
TEST_BIN  := $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRC))
# Tools the test scripts use (not test cases themselves): the strict JSON checker.
TOOL_BIN  := $(BUILD)/tests/json_strict

BINS := $(BUILD)/ridgefit $(BUILD)/ridge-board $(BUILD)/ridge-sim
LIBS := $(BUILD)/libboard.a $(BUILD)/libsimcommon.a $(BUILD)/libscanio.a $(BUILD)/libsynth.a $(BUILD)/libhal.a \
        $(BUILD)/libcore.a

.PHONY: all run test tests bench corpus corpus-negatives sanitize fuzz check-embedded install clean deps deps-test
.DEFAULT_GOAL := all

all: $(BINS)

$(BUILD)/obj/core/%.o: core/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CORE_CFLAGS) -c $< -o $@

$(BUILD)/obj/%.o: %.c | $(BUILD)/gen/build_info.h
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(PKG_CFLAGS) -I$(BUILD)/gen -c $< -o $@

# build_info.h: RIDGEFIT_VERSION (the VERSION file) and RIDGEFIT_COMMIT (the commit built from, "+dirty"
# with local changes; "unknown" outside git), so every binary and JSON result names the software that
# made it. Rewritten only when its text changes, so an unchanged tree rebuilds nothing.
BUILD_COMMIT = $(shell git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)$(shell git diff --quiet HEAD -- 2>/dev/null || echo +dirty)
.PHONY: FORCE
$(BUILD)/gen/build_info.h: FORCE
	@mkdir -p $(dir $@)
	@printf '#define RIDGEFIT_VERSION "%s"\n#define RIDGEFIT_COMMIT "%s"\n' "$$(cat VERSION)" "$(BUILD_COMMIT)" > $@.tmp
	@if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi

$(BUILD)/libcore.a: $(CORE_OBJ)
$(BUILD)/libhal.a: $(HAL_OBJ)
$(BUILD)/libboard.a: $(BOARD_OBJ)
$(BUILD)/libsimcommon.a: $(call obj,$(SIM_COMMON_SRC))
$(BUILD)/libscanio.a: $(call obj,$(SIM_SCANIO_SRC))
$(BUILD)/libsynth.a: $(call obj,$(SIM_SYNTH_SRC))
$(LIBS):
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^ $(if $^,,--)


$(BUILD)/ridgefit: $(CLI_OBJ) $(LIBS)
	$(CC) $(OPT) $(SAN) -g -o $@ $(CLI_OBJ) -Wl,--start-group $(LIBS) -Wl,--end-group $(LDLIBS_ALL)
$(BUILD)/ridge-sim: $(RSIM_OBJ) $(LIBS)
	$(CC) $(OPT) $(SAN) -g -o $@ $(RSIM_OBJ) -Wl,--start-group $(LIBS) -Wl,--end-group $(LDLIBS_ALL)
$(BUILD)/ridge-board: $(call obj,board/main.c) $(LIBS)
	$(CC) $(OPT) $(SAN) -g -o $@ $< -Wl,--start-group $(LIBS) -Wl,--end-group $(LDLIBS_ALL)

$(BUILD)/tests/%: $(call obj,tests/%.c) $(LIBS)
	@mkdir -p $(dir $@)
	$(CC) $(OPT) $(SAN) -g -o $@ $< -Wl,--start-group $(LIBS) -Wl,--end-group $(LDLIBS_ALL)
$(BUILD)/obj/tests/%.o: tests/%.c | $(BUILD)/gen/build_info.h
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Wno-conversion -Wno-double-promotion $(PKG_CFLAGS) -I$(BUILD)/gen -c $< -o $@

# Test-only LD_PRELOAD shim (a slow or failing fdatasync for the board's log; no hook in the product).
SHIM := $(BUILD)/tests/slow_fdatasync.so
$(SHIM): tests/shim/slow_fdatasync.c
	@mkdir -p $(dir $@)
	$(CC) -std=c11 -Wall -Wextra -Werror -O2 -g -fPIC -shared -o $@ $< -ldl

tests: $(BINS) $(TEST_BIN) $(TOOL_BIN) $(SHIM)

# The acceptance corpus of issue 9 (tests/corpus/README.md): several hundred synthesised scans fitted
# and tabulated per category, with the issue's gates as PASS/FAIL lines. Also the last step of `make bench`.
CORPUS_OBJ := $(call obj,$(wildcard tests/corpus/*.c))
$(BUILD)/corpus: $(CORPUS_OBJ) $(LIBS)
	$(CC) $(OPT) $(SAN) -g -o $@ $(CORPUS_OBJ) -Wl,--start-group $(LIBS) -Wl,--end-group $(LDLIBS_ALL)
corpus: deps-test
	@$(MAKE) --no-print-directory all $(BUILD)/corpus
	@$(BUILD)/corpus --ridgefit $(BUILD)/ridgefit --csv $(BUILD)/corpus.csv
# The refusals' gate over many seeds: the negatives (flat, wavy, step, cluttered: 37 per seed) at seeds
# 1-40, 1,480 scenes, one fit each. Also part of `make bench`.
NEG_SEEDS ?= 1-40
corpus-negatives: deps-test
	@$(MAKE) --no-print-directory all $(BUILD)/corpus
	@$(BUILD)/corpus --seeds $(NEG_SEEDS) --only neg_ --runs 1 --ridgefit $(BUILD)/ridgefit --csv $(BUILD)/corpus_negatives.csv

deps:
	@bash .ci/deps.sh build
deps-test:
	@bash .ci/deps.sh test

# The main job: ridge-board on loopback, ridge-sim replaying the shipped recorded scan into it.
run: deps
	@$(MAKE) --no-print-directory all
	@bash sim/run_demo.sh $(BUILD)

test: deps-test
	@$(MAKE) --no-print-directory tests
	@BUILD=$(BUILD) bash tests/run.sh $(T)

# The whole suite again under AddressSanitizer and UndefinedBehaviorSanitizer.
sanitize: deps-test
	@$(MAKE) --no-print-directory BUILD=build/san OPT=-O1 CORE_OPT=-O1 \
	    SAN="-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=all" tests
	@BUILD=build/san ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 bash tests/run.sh $(T)

FUZZ_SECONDS ?= 60
FUZZ_BOARD_SECONDS ?= $(FUZZ_SECONDS)
fuzz: deps-test $(BUILD)/gen/build_info.h
	@BUILD=$(BUILD) FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_BOARD_SECONDS=$(FUZZ_BOARD_SECONDS) FUZZ_PKGS="$(PKGS)" \
	    bash tests/fuzz/run.sh

check-embedded: deps-test
	@bash tests/check_embedded.sh $(BUILD)

bench: deps-test
	@$(MAKE) --no-print-directory all $(BUILD)/corpus
	@BUILD=$(BUILD) bash tests/bench/run.sh

install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/ridgefit $(DESTDIR)$(PREFIX)/share/doc/ridgefit
	install -m 755 $(BINS) $(DESTDIR)$(PREFIX)/bin/
	install -m 644 $(wildcard board/*.conf) $(DESTDIR)$(PREFIX)/share/ridgefit/
	install -m 644 README.md $(wildcard board/REGISTERS.md) $(DESTDIR)$(PREFIX)/share/doc/ridgefit/

clean:
	rm -rf $(BUILD) build/san build/fuzz

# Issue 12's targets, each in its own file: the Cortex-M4F image (check-target), the armhf/arm64
# builds under qemu-user (cross, cross-test), ridge-board as a systemd service (make install).
include mk/target.mk
include mk/cross.mk
include mk/service.mk

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
