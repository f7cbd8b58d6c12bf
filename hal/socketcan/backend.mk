# hal/socketcan — the SocketCAN HAL back end of the controller process
# (hal_can: `weldtrack ctrl --hal can`), one object linked into weldtrack and
# the unit tests. The CAN protocol itself (the messages, the raw socket) is
# proto/can; the simulator's CAN mode is host/sim_can.c. The vcan test that
# exercises the socket on a live bus is tests/can/tests.mk (`make can-vcan-test`).
HALCAN_SRC := hal/socketcan/hal_can.c

define socketcan_variant
$(BUILD)/obj/$(1)/hal/socketcan/%.o: hal/socketcan/%.c | $(CAN_GEN_H)
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_WARN) -Wconversion $$(VAR_CFLAGS_$(1)) $$(INC) -MMD -MP -c $$< -o $$@
endef
$(eval $(call socketcan_variant,rel))
$(eval $(call socketcan_variant,asan))

HALCAN_OBJS_rel  := $(patsubst hal/socketcan/%.c,$(BUILD)/obj/rel/hal/socketcan/%.o,$(HALCAN_SRC))
HALCAN_OBJS_asan := $(patsubst hal/socketcan/%.c,$(BUILD)/obj/asan/hal/socketcan/%.o,$(HALCAN_SRC))
HOST_EXTRA_OBJS      += $(HALCAN_OBJS_rel)
HOST_EXTRA_OBJS_asan += $(HALCAN_OBJS_asan)

INC += -Ihal/socketcan
$(foreach v,rel asan,$(BUILD)/obj/$(v)/tests/unit/test_canmsg.o $(BUILD)/obj/$(v)/tests/unit/test_can_db.o $(BUILD)/obj/$(v)/tests/unit/test_canjob.o): $(CAN_GEN_H)
# the supervisor's CAN transport and the simulator's CAN mode pack and unpack frames too
$(foreach v,rel asan,$(BUILD)/obj/$(v)/host/run/tr_can.o $(BUILD)/obj/$(v)/host/sim_can.o): $(CAN_GEN_H)
