# can/ — the CAN protocol. can/weldtrack.dbc is the single source of every
# frame; everything below is generated from it in the build:
#
#   $(BUILD)/gen/wt_can.[ch]     pack/unpack of raw signal values (cantools'
#                                C generator, integer-only, float range checks)
#   $(BUILD)/gen/wt_can_db.[ch]  IDs, lengths, rates, E2E configs and signal
#                                scaling descriptors (can/gen_can_db.py)
#   $(BUILD)/gen/wt_can_probe_tab.c  test glue for tests/can/codec_probe.c
#
# Both C units are firmware: compiled with FW_WARN (-Wconversion
# -Wdouble-promotion ...), linked into the host programs and tests
# (HOST_EXTRA_OBJS), cross-compiled for Cortex-M4F and symbol-checked
# (`make can-arm`, a TEST_STEPS entry).

CAN_DBC      := can/weldtrack.dbc
CAN_PY       := $(VENV)/bin/python
CANTOOLS_GEN := --database-name wt_can --no-floating-point-numbers --use-float
CAN_GEN_H    := $(BUILD)/gen/wt_can.h $(BUILD)/gen/wt_can_db.h

$(BUILD)/gen/wt_can.c $(BUILD)/gen/wt_can.h &: $(CAN_DBC)
	@mkdir -p $(@D)
	$(CAN_PY) -m cantools generate_c_source $(CANTOOLS_GEN) -o $(@D) $(CAN_DBC) >/dev/null

$(BUILD)/gen/wt_can_db.c $(BUILD)/gen/wt_can_db.h $(BUILD)/gen/wt_can_probe_tab.c &: $(CAN_DBC) can/gen_can_db.py
	@mkdir -p $(@D)
	$(CAN_PY) can/gen_can_db.py $(CAN_DBC) $(@D) --probe

define can_variant
$(BUILD)/obj/$(1)/can/%.o: $(BUILD)/gen/%.c $(CAN_GEN_H)
	@mkdir -p $$(@D)
	$$(CC) $$(FW_WARN) $$(VAR_CFLAGS_$(1)) $$(INC) -MMD -MP -c $$< -o $$@
endef
$(eval $(call can_variant,rel))
$(eval $(call can_variant,asan))

CAN_OBJS_rel  := $(BUILD)/obj/rel/can/wt_can.o $(BUILD)/obj/rel/can/wt_can_db.o
CAN_OBJS_asan := $(BUILD)/obj/asan/can/wt_can.o $(BUILD)/obj/asan/can/wt_can_db.o
HOST_EXTRA_OBJS      += $(CAN_OBJS_rel)
HOST_EXTRA_OBJS_asan += $(CAN_OBJS_asan)

# Sources that include the generated headers wait for them (the first build).
$(BUILD)/obj/rel/tests/unit/test_can_db.o $(BUILD)/obj/asan/tests/unit/test_can_db.o: $(CAN_GEN_H)
$(BUILD)/obj/rel/tests/unit/test_e2e_db.o $(BUILD)/obj/asan/tests/unit/test_e2e_db.o: $(CAN_GEN_H)

# Cortex-M4F: the generated codec and database as firmware objects.
CAN_ARM_OBJS := $(BUILD)/arm/m4f/can/wt_can.o $(BUILD)/arm/m4f/can/wt_can_db.o
$(BUILD)/arm/m4f/can/%.o: $(BUILD)/gen/%.c $(CAN_GEN_H)
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_CFLAGS) -I$(BUILD)/gen -c $< -o $@

.PHONY: can-arm
can-arm: $(CAN_ARM_OBJS) $(CAN_OBJS_rel)
	$(ARM_SIZE) $(CAN_ARM_OBJS)
	NM=$(ARM_PREFIX)nm scripts/check-fw-symbols.sh $(CAN_ARM_OBJS)
	scripts/check-fw-symbols.sh $(CAN_OBJS_rel)

TEST_STEPS += can-arm
