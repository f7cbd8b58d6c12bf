# weldtrack — top-level build.  `make help` lists the targets.
#
# Layout of the build (all out of tree, under $(BUILD)):
#   $(BUILD)/bin/weldtrack        the host command line
#   $(BUILD)/lib/libwtfw.a        firmware/ built for the host (float core)
#   $(BUILD)/lib/libwthost.a      host/ helpers (robot files, CLI pieces), minus main
#   $(BUILD)/tests/<name>         unit tests (CMocka), $(BUILD)/asan/tests/<name> sanitized
#   $(BUILD)/arm/                 Cortex-M4F (and M3) cross builds
# Modules add themselves through fragments (see "fragments" below)
# (sim/sim.mk, lcmtypes/lcmtypes.mk, hal/<backend>/backend.mk, ...).

BUILD ?= build
VENV  ?= .venv
CC    ?= gcc
CXX   ?= g++
ARM_PREFIX ?= arm-none-eabi-
PYTHON ?= python3

ifeq ($(origin CC),default)
CC := gcc
endif
ifeq ($(origin CXX),default)
CXX := g++
endif

FW_WARN   := -std=c11 -Wall -Wextra -Werror -Wconversion -Wdouble-promotion -Wshadow -Wfloat-equal
HOST_WARN := -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra -Werror -Wshadow -DWT_SRC_DIR=\"$(CURDIR)\"
CXX_WARN  := -std=c++17 -Wall -Wextra -Werror -Wno-deprecated-copy
OPT       := -O2 -g
SAN       := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
INC       := -Ifirmware -Ihost -Ihal -I$(BUILD)/gen

KDL_CFLAGS := $(shell pkg-config --cflags orocos-kdl eigen3 2>/dev/null)
KDL_LIBS   := $(shell pkg-config --libs orocos-kdl 2>/dev/null)

# ---------------------------------------------------------------- sources
FW_SRC      := $(sort $(wildcard firmware/*.c))
HOST_SRC    := $(filter-out host/main.c,$(sort $(wildcard host/*.c host/*/*.c)))
TESTLIB_SRC := $(sort $(wildcard tests/support/*.c))
UNIT_C      := $(sort $(wildcard tests/unit/test_*.c))
UNIT_CXX    := $(sort $(wildcard tests/unit/test_*.cpp))
ROBOTS      := $(sort $(wildcard robots/*.robot))

# Fragments append to these.
HOST_EXTRA_OBJS      :=  # extra objects linked into weldtrack and the unit tests
HOST_EXTRA_OBJS_asan :=  # the same, sanitized, for the ASan unit tests
HOST_EXTRA_LIBS      :=  # extra -l flags for weldtrack and tests
HOST_LAYER_OBJS      :=  # host-layer objects a fragment builds (C++): archived into libwthost
HOST_LAYER_OBJS_asan :=  # the same, sanitized
ALL_TARGETS          :=  # built by `make all`
TEST_STEPS           :=  # phony targets run by `make test` after the unit tests
BENCH_STEPS          :=  # phony targets run by `make bench`

# objects of a variant: $(call objs,VARIANT,SOURCES)
objs = $(patsubst %.c,$(BUILD)/obj/$(1)/%.o,$(filter %.c,$(2))) \
       $(patsubst %.cpp,$(BUILD)/obj/$(1)/%.o,$(filter %.cpp,$(2)))

# ---------------------------------------------------------------- fragments
# Each module folder may add a fragment: can/can.mk, sim/sim.mk, lcmtypes/lcmtypes.mk,
# hal/<backend>/backend.mk, tests/<kind>/tests.mk.  They are read here, before
# the rules below expand the lists above.
include $(sort $(wildcard can/*.mk sim/*.mk lcmtypes/*.mk hal/*/backend.mk proto/*.mk tests/*/tests.mk host/*.mk))

.PHONY: paper all test demo deps deps-check firmware-arm bench clean help unit unit-asan cli-tests fw-symbols include-check
.DEFAULT_GOAL := all

# ---------------------------------------------------------------- generated
$(BUILD)/gen/presets.c: $(ROBOTS) scripts/embed-robots.sh
	@mkdir -p $(@D)
	scripts/embed-robots.sh $(ROBOTS) > $@.tmp && mv $@.tmp $@

# ---------------------------------------------------------------- object rules

VAR_CFLAGS_rel  := $(OPT)
VAR_CFLAGS_asan := -O1 -g $(SAN)

define variant_rules
$(BUILD)/obj/$(1)/firmware/%.o: firmware/%.c | $(BUILD)/gen/presets.c
	@mkdir -p $$(@D)
	$$(CC) $$(FW_WARN) $$(VAR_CFLAGS_$(1)) $$(INC) -MMD -MP -c $$< -o $$@
$(BUILD)/obj/$(1)/host/%.o: host/%.c | $(BUILD)/gen/presets.c
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_WARN) $$(VAR_CFLAGS_$(1)) $$(INC) -MMD -MP -c $$< -o $$@
$(BUILD)/obj/$(1)/tests/%.o: tests/%.c | $(BUILD)/gen/presets.c
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_WARN) -Wno-unused-parameter $$(VAR_CFLAGS_$(1)) $$(INC) -Itests/support -MMD -MP -c $$< -o $$@
$(BUILD)/obj/$(1)/tests/%.o: tests/%.cpp | $(BUILD)/gen/presets.c
	@mkdir -p $$(@D)
	$$(CXX) $$(CXX_WARN) $$(VAR_CFLAGS_$(1)) $$(INC) -Itests/support $$(KDL_CFLAGS) -MMD -MP -c $$< -o $$@
$(BUILD)/obj/$(1)/gen/%.o: $(BUILD)/gen/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_WARN) $$(VAR_CFLAGS_$(1)) $$(INC) -c $$< -o $$@
endef
$(eval $(call variant_rules,rel))
$(eval $(call variant_rules,asan))

FW_OBJS_rel    := $(call objs,rel,$(FW_SRC))
FW_OBJS_asan   := $(call objs,asan,$(FW_SRC))
HOST_OBJS_rel  := $(call objs,rel,$(HOST_SRC)) $(BUILD)/obj/rel/gen/presets.o
HOST_OBJS_asan := $(call objs,asan,$(HOST_SRC)) $(BUILD)/obj/asan/gen/presets.o
TLIB_OBJS_rel  := $(call objs,rel,$(TESTLIB_SRC))
TLIB_OBJS_asan := $(call objs,asan,$(TESTLIB_SRC))

$(BUILD)/lib/libwtfw.a: $(FW_OBJS_rel)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(BUILD)/lib/libwtfw-asan.a: $(FW_OBJS_asan)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(BUILD)/lib/libwthost.a: $(HOST_OBJS_rel) $(HOST_LAYER_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(BUILD)/lib/libwthost-asan.a: $(HOST_OBJS_asan) $(HOST_LAYER_OBJS_asan)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

LIBS_rel  = $(BUILD)/lib/libwthost.a $(BUILD)/lib/libwtfw.a
LIBS_asan = $(BUILD)/lib/libwthost-asan.a $(BUILD)/lib/libwtfw-asan.a
# The link line in the layers' order (docs/architecture.md): host, then what
# the fragments add (HAL back ends, protocols, generated code, the simulator),
# then the firmware; each only needs what comes after it, so no --start-group.
LINK_rel  = $(BUILD)/lib/libwthost.a $(HOST_EXTRA_OBJS) $(BUILD)/lib/libwtfw.a
LINK_asan = $(BUILD)/lib/libwthost-asan.a $(HOST_EXTRA_OBJS_asan) $(BUILD)/lib/libwtfw-asan.a

# ---------------------------------------------------------------- programs
$(BUILD)/bin/weldtrack: $(BUILD)/obj/rel/host/main.o $(HOST_EXTRA_OBJS) $(LIBS_rel)
	@mkdir -p $(@D)
	$(CXX) $(OPT) -o $@ $(BUILD)/obj/rel/host/main.o $(LINK_rel) $(HOST_EXTRA_LIBS) -lm -lpthread

ALL_TARGETS += $(BUILD)/bin/weldtrack

# The version `weldtrack --version` prints: VERSION (the release) and git
# describe, in $(BUILD)/gen/version.h, rewritten only when it changes.
WT_VERSION := $(strip $(shell cat VERSION 2>/dev/null || echo unknown))$(shell git describe --always --dirty 2>/dev/null | sed 's/^/ (git /;s/$$/)/')
$(BUILD)/gen/version.h: FORCE
	@mkdir -p $(@D)
	@printf '#define WT_VERSION "%s"\n' '$(WT_VERSION)' > $@.tmp
	@if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi
$(BUILD)/obj/rel/host/main.o $(BUILD)/obj/asan/host/main.o: $(BUILD)/gen/version.h
FORCE: # (no file of that name: always out of date)


# ---------------------------------------------------------------- unit tests
UNIT_NAMES := $(notdir $(basename $(UNIT_C) $(UNIT_CXX)))
UNIT_BINS_rel  := $(addprefix $(BUILD)/tests/,$(UNIT_NAMES))
UNIT_BINS_asan := $(addprefix $(BUILD)/asan/tests/,$(UNIT_NAMES))

define unit_rule
$(BUILD)/tests/$(1): $$(call objs,rel,$(2)) $$(TLIB_OBJS_rel) $$(LIBS_rel) $$(HOST_EXTRA_OBJS)
	@mkdir -p $$(@D)
	$$(CXX) $$(OPT) -o $$@ $$(call objs,rel,$(2)) $$(TLIB_OBJS_rel) $$(LINK_rel) $$(HOST_EXTRA_LIBS) $$(KDL_LIBS) -lcmocka -lm -lpthread
$(BUILD)/asan/tests/$(1): $$(call objs,asan,$(2)) $$(TLIB_OBJS_asan) $$(LIBS_asan) $$(HOST_EXTRA_OBJS_asan)
	@mkdir -p $$(@D)
	$$(CXX) $$(SAN) -o $$@ $$(call objs,asan,$(2)) $$(TLIB_OBJS_asan) $$(LINK_asan) $$(HOST_EXTRA_LIBS) $$(KDL_LIBS) -lcmocka -lm -lpthread
endef
$(foreach t,$(UNIT_C) $(UNIT_CXX),$(eval $(call unit_rule,$(notdir $(basename $(t))),$(t))))

# Run a list of test binaries; report every failure, fail if any failed.
define run_tests
	@fails=""; for t in $(1); do \
	  echo "== $$t"; \
	  if ! ( cd $(CURDIR) && $$t ); then fails="$$fails $$t"; fi; \
	done; \
	if [ -n "$$fails" ]; then echo "FAILED:$$fails"; exit 1; else echo "all $(words $(1)) passed: $(2)"; fi
endef

unit: $(UNIT_BINS_rel) $(BUILD)/bin/weldtrack
	$(call run_tests,$(UNIT_BINS_rel),unit tests)

unit-asan: $(UNIT_BINS_asan) $(BUILD)/bin/weldtrack
	$(call run_tests,$(UNIT_BINS_asan),unit tests under ASan+UBSan)

# Command-line tests: every tests/cli/*.sh gets the binary in $WELDTRACK.
CLI_TESTS := $(sort $(wildcard tests/cli/test_*.sh))
cli-tests: $(BUILD)/bin/weldtrack
	@fails=""; for t in $(CLI_TESTS); do echo "== $$t"; \
	  WELDTRACK=$(CURDIR)/$(BUILD)/bin/weldtrack BUILD=$(BUILD) bash $$t || fails="$$fails $$t"; done; \
	if [ -n "$$fails" ]; then echo "FAILED:$$fails"; exit 1; else echo "all $(words $(CLI_TESTS)) command-line tests passed"; fi

# The folders depend only downward (docs/architecture.md): every include
# checked against the layers' rules, and the checker against a tree of its own.
.PHONY: include-check
include-check:
	$(PYTHON) scripts/check-includes.py --self-test
	$(PYTHON) scripts/check-includes.py .

# The firmware must not allocate or do stdio: check the objects, not the sources.
fw-symbols: $(FW_OBJS_rel)
	scripts/check-fw-symbols.sh $(FW_OBJS_rel)
	scripts/check-fw-symbols.sh --self-test

# ---------------------------------------------------------------- top-level
all: $(ALL_TARGETS)

deps:
	scripts/deps.sh install

deps-check:
	@scripts/deps.sh check >/dev/null 2>&1 || scripts/deps.sh install

test: deps-check
	$(MAKE) --no-print-directory all
	$(MAKE) --no-print-directory firmware-arm
	$(MAKE) --no-print-directory fw-symbols
	$(MAKE) --no-print-directory include-check
	$(MAKE) --no-print-directory unit
	$(MAKE) --no-print-directory unit-asan
	$(MAKE) --no-print-directory cli-tests
	@# one step after the other (two TCG VM boots at once would starve a 2-core machine)
	@for step in $(TEST_STEPS); do $(MAKE) --no-print-directory $$step || exit 1; done
	@echo "make test: all green"

demo: deps-check
	$(MAKE) --no-print-directory all
	scripts/demo.sh $(BUILD)/bin/weldtrack $(BUILD)/demo

paper: deps-check
	$(MAKE) --no-print-directory all
	scripts/paper-examples.sh $(BUILD)/bin/weldtrack

bench: deps-check
	$(MAKE) --no-print-directory all
	$(if $(strip $(BENCH_STEPS)),$(MAKE) --no-print-directory $(BENCH_STEPS),@echo "no benchmarks yet")

clean:
	rm -rf $(BUILD)

help:
	@echo "make            build every host program into $(BUILD)/"
	@echo "make demo       the main job (installs missing dependencies first)"
	@echo "make test       build and run every test (installs missing dependencies first)"
	@echo "make paper      the paper's worked examples (§3.2 successive approximation, Table 1)"
	@echo "make deps       install what a fresh Debian 12 lacks (apt-get; PyPI into $(VENV))"
	@echo "make firmware-arm  cross-compile firmware/ for Cortex-M4F (and M3), print sizes"
	@echo "make bench      benchmarks (speed and memory targets)"
	@echo "make clean      remove $(BUILD)/"
	@echo ""
	@echo "make unit / unit-asan    the unit tests (plain / ASan+UBSan)"
	@echo "make cli-tests           the command-line tests (tests/cli/test_*.sh)"
	@echo "make fw-symbols          check the firmware objects use no heap, stdio or exit"
	@echo "make include-check       every #include against the folders' layers (docs/architecture.md)"
	@echo "make spy [LCM_URL=…]     lcm-spy on a live system, every weldtrack type decodable (needs a display)"
	@echo "make lcm-tests, lcm-transport-tests   the LCM message and two-process transport tests"
	@echo "make lcm-multihost-test  controller, simulator, supervisor and lcm-logger on four network namespaces (docs/lcm.md)"
	@echo "make hil-can             hardware in the loop over (virtual) CAN: controller and simulator on vcan0"
	@echo "make can-vcan-test       the live-bus CAN tests (in a VM where the kernel has no vcan)"
	@echo "make can-codec-test, can-busload-test, can-vcan-run-test, can-arm   CAN codec, bus load, the vcan runner, the M4F CAN build"
	@echo "make arm-selftest, arm-selftest-fixed, arm-ctl-check   the Cortex-M images' self-tests under QEMU"
	@echo "make arm-bench-ctl, arm-bench-fixed, bench-m4-law, bench-seam, bench-seam-m4f, sim-bench   single benchmarks"
	@echo "make arm-bench-ctl-m3, bench-kdl, prof-m4f   the control cycle on the M3, weldtrack beside Orocos KDL, the M4F per-function profile"
	@echo "make bench-results   every benchmark into $(BUILD)/bench/results.json"
	@echo "make seam-m4f-check      the f32 seam path's correctness on the M4F (under QEMU)"
	@echo "make install PREFIX=/usr/local [DESTDIR=]   the command, the firmware library + headers + pkg-config, completion"
	@echo "make uninstall PREFIX=…  remove what install put there"
	@echo "make embed-test          docs/embedding.md's example: built from an installed prefix, a weld in a few thousand cycles"
	@echo "make fuzz-test           the libFuzzer targets: seed corpora replayed + 30 s each (FUZZ_SECONDS); fuzz-build builds them"
	@echo "make fuzz                the same, 1800 s per target (FUZZ_LONG_SECONDS); fuzz-seeds regenerates the binary seeds"
	@echo "make analyze             cppcheck on firmware/ and hal/: no findings"
	@echo "make coverage            firmware/ line coverage of the unit tests (gcovr), at least COV_MIN (90) %"

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
