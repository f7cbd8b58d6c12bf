# tests/fuzz — libFuzzer harnesses (Debian's clang-16 + libclang-rt-16-dev,
# installed by `make deps`) on the real parsers and decoders, with ASan and
# UBSan:
#
#   robot    host/robotfile.h   robot files
#   seam     host/seamspec.h    seam specs, then the seam's init and evaluation
#   weave    host/seamspec.h    weave specs against the firmware's range table
#   number   host/units.h       numbers and quantities; host/json.h strings
#   can      firmware/wt_e2e.h  the E2E check from any state, the frame decoders
#            (proto/can/wt_canmsg.h)
#   lcm      proto/lcm/wt_lcm_msg.h  every message kind, decode/encode fixed point
#   job      proto/common/wt_jobmsg.h  the job message (with and without a right CRC)
#   jobfile  host/jobfile.h     job files (TOML by toml++, INI by inih) into run's options
#
#   make fuzz-test   (a make test step) replays every seed corpus
#                    tests/fuzz/corpus/TARGET/ and fuzzes each target for
#                    FUZZ_SECONDS (30) more; fails on any crash, leak, UB,
#                    property failure or timeout (the input is saved in
#                    $(BUILD)/fuzz/crash-TARGET-*)
#   make fuzz        the same for FUZZ_LONG_SECONDS (1800) per target
#
# Every crash found becomes a corpus entry (after the fix): copy the saved
# input to tests/fuzz/corpus/TARGET/ with a name saying what it was.
# A new target: tests/fuzz/fuzz_NAME.c (LLVMFuzzerTestOneInput), its objects
# in FUZZ_OBJS_NAME below, a seed corpus tests/fuzz/corpus/NAME/, and NAME in
# FUZZ_TARGETS.

FUZZ_CC      ?= clang-16
FUZZ_DIR     := $(BUILD)/fuzz
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_FWFLAGS := -std=c11 -g -O1 -fno-omit-frame-pointer $(FUZZ_SAN) -fsanitize=fuzzer-no-link
FUZZ_CFLAGS  := $(FUZZ_FWFLAGS) -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -DWT_SRC_DIR=\"$(CURDIR)\"
FUZZ_TARGETS := robot seam weave number can lcm job jobfile
FUZZ_CXX     ?= clang++-16
FUZZ_SECONDS ?= 30
FUZZ_LONG_SECONDS ?= 1800

# objects: the source path under $(FUZZ_DIR)/obj (generated sources from $(BUILD)/gen)
fuzz_obj = $(patsubst $(BUILD)/gen/%.c,$(FUZZ_DIR)/obj/gen/%.o,$(patsubst %.c,$(FUZZ_DIR)/obj/%.o,$(1)))

$(FUZZ_DIR)/obj/firmware/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FWFLAGS) $(INC) -MMD -MP -c $< -o $@
# lcm-gen's decoder copies an empty array to lcm_malloc(0) = NULL (memcpy of 0
# bytes): not ours to fix, so UBSan's nonnull-attribute check is off for the
# generated types only (as in lcmtypes/lcmtypes.mk's ASan build)
$(call fuzz_obj,$(LCM_GEN_C)): FUZZ_CFLAGS += -fno-sanitize=nonnull-attribute
$(FUZZ_DIR)/obj/gen/%.o: $(BUILD)/gen/%.c | $(LCM_GEN_STAMP)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) $(INC) -isystem $(LCM_INC) -c $< -o $@
$(FUZZ_DIR)/obj/%.o: %.c $(BUILD)/gen/presets.c $(CAN_GEN_H) | $(LCM_GEN_STAMP)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) $(INC) -isystem $(LCM_INC) -Itests/fuzz -MMD -MP -c $< -o $@
$(FUZZ_DIR)/obj/%.o: %.cpp $(BUILD)/gen/presets.c
	@mkdir -p $(@D)
	$(FUZZ_CXX) -std=c++17 -g -O1 -fno-omit-frame-pointer $(FUZZ_SAN) -fsanitize=fuzzer-no-link $(CAD_CXXFLAGS) $(INC) \
	  -DWT_SRC_DIR=\"$(CURDIR)\" -MMD -MP -c $< -o $@

FUZZ_HOST := host/units.c host/robotfile.c host/textfile.c host/seamspec.c host/seam_points.c host/paths.c host/json.c host/wpspec.c host/kvlist.c host/cli.c \
             $(BUILD)/gen/presets.c
FUZZ_COMMON := $(call fuzz_obj,$(FW_SRC) $(FUZZ_HOST))
FUZZ_OBJS_robot  := $(FUZZ_COMMON)
FUZZ_OBJS_seam   := $(FUZZ_COMMON)
FUZZ_OBJS_weave  := $(FUZZ_COMMON)
FUZZ_OBJS_number := $(FUZZ_COMMON)
FUZZ_OBJS_can    := $(FUZZ_COMMON) $(call fuzz_obj,proto/can/wt_canmsg.c $(BUILD)/gen/wt_can.c $(BUILD)/gen/wt_can_db.c)
FUZZ_OBJS_lcm    := $(FUZZ_COMMON) $(call fuzz_obj,proto/lcm/wt_lcm_msg.c $(LCM_GEN_C))
FUZZ_LIBS_lcm    := $(LCM_LDLIBS)  # the generated types' subscribe helpers (never called)
FUZZ_OBJS_job    := $(FUZZ_COMMON) $(call fuzz_obj,proto/common/wt_jobmsg.c)
FUZZ_OBJS_jobfile := $(FUZZ_COMMON) $(call fuzz_obj,host/jobfile.c host/cli.c host/cliopts.c) \
                     $(FUZZ_DIR)/obj/host/jobfile_toml.o
FUZZ_LIBS_jobfile := $(CAD_LIBS)
FUZZ_LD_jobfile   := $(FUZZ_CXX)  # toml++: the C++ runtime

FUZZ_BINS := $(addprefix $(FUZZ_DIR)/fuzz_,$(FUZZ_TARGETS))
define fuzz_target
$(FUZZ_DIR)/fuzz_$(1): $(FUZZ_DIR)/obj/tests/fuzz/fuzz_$(1).o $$(FUZZ_OBJS_$(1))
	$$(or $$(FUZZ_LD_$(1)),$$(FUZZ_CC)) $$(FUZZ_SAN) -fsanitize=fuzzer -o $$@ $$^ $$(FUZZ_LIBS_$(1)) -lm
endef
$(foreach t,$(FUZZ_TARGETS),$(eval $(call fuzz_target,$(t))))

# The binary seeds (can, lcm) from the protocols themselves: `make fuzz-seeds`.
$(FUZZ_DIR)/seeds: $(BUILD)/obj/rel/tests/fuzz/seeds.o $(TLIB_OBJS_rel) $(HOST_EXTRA_OBJS) $(LIBS_rel)
	@mkdir -p $(@D)
	$(CXX) -o $@ $(BUILD)/obj/rel/tests/fuzz/seeds.o $(TLIB_OBJS_rel) $(LINK_rel) $(HOST_EXTRA_LIBS) -lcmocka -lm -lpthread
$(BUILD)/obj/rel/tests/fuzz/seeds.o: $(CAN_GEN_H) | $(LCM_GEN_STAMP)
.PHONY: fuzz-seeds
fuzz-seeds: $(FUZZ_DIR)/seeds
	@mkdir -p tests/fuzz/corpus/job
	$(FUZZ_DIR)/seeds tests/fuzz/corpus/can tests/fuzz/corpus/lcm tests/fuzz/corpus/job

.PHONY: fuzz fuzz-test fuzz-build
fuzz-build: $(FUZZ_BINS)
fuzz-test: $(FUZZ_BINS)
	bash tests/fuzz/run.sh $(FUZZ_DIR) $(FUZZ_SECONDS) $(FUZZ_TARGETS)
fuzz: $(FUZZ_BINS)
	bash tests/fuzz/run.sh $(FUZZ_DIR) $(FUZZ_LONG_SECONDS) $(FUZZ_TARGETS)

TEST_STEPS += fuzz-test
-include $(shell find $(FUZZ_DIR)/obj -name '*.d' 2>/dev/null)
