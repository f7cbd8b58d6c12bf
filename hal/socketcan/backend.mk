# hal/socketcan — Linux SocketCAN raw sockets (classic + FD, filters, error
# frames, E2E-checked receive). The only folder with Linux CAN headers.
# Linked into the host programs and unit tests; the vcan test that exercises
# it on a live bus is tests/can/tests.mk (`make can-vcan-test`).

SOCKETCAN_SRC := hal/socketcan/wt_socketcan.c hal/socketcan/wt_canmsg.c
# the HAL back end (the simulator's CAN mode is host/sim_can.c)
HALCAN_SRC    := hal/socketcan/hal_can.c

define socketcan_variant
$(BUILD)/obj/$(1)/hal/socketcan/%.o: hal/socketcan/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_WARN) -Wconversion $$(VAR_CFLAGS_$(1)) $$(INC) -MMD -MP -c $$< -o $$@
endef
$(eval $(call socketcan_variant,rel))
$(eval $(call socketcan_variant,asan))

SOCKETCAN_OBJS_rel  := $(patsubst hal/socketcan/%.c,$(BUILD)/obj/rel/hal/socketcan/%.o,$(SOCKETCAN_SRC))
SOCKETCAN_OBJS_asan := $(patsubst hal/socketcan/%.c,$(BUILD)/obj/asan/hal/socketcan/%.o,$(SOCKETCAN_SRC))
HALCAN_OBJS_rel  := $(patsubst hal/socketcan/%.c,$(BUILD)/obj/rel/hal/socketcan/%.o,$(HALCAN_SRC))
HALCAN_OBJS_asan := $(patsubst hal/socketcan/%.c,$(BUILD)/obj/asan/hal/socketcan/%.o,$(HALCAN_SRC))
HOST_EXTRA_OBJS      += $(SOCKETCAN_OBJS_rel) $(HALCAN_OBJS_rel)
HOST_EXTRA_OBJS_asan += $(SOCKETCAN_OBJS_asan) $(HALCAN_OBJS_asan)

# The HAL back end (hal_can.c: `weldtrack ctrl --hal can`), the protocol
# messages (wt_canmsg.c); the simulator's CAN mode (host/sim_can.c: `weldtrack
# sim --io can`) include the generated codec and host/ headers.
INC += -Ihal/socketcan
$(SOCKETCAN_OBJS_rel) $(SOCKETCAN_OBJS_asan) $(HALCAN_OBJS_rel) $(HALCAN_OBJS_asan): $(CAN_GEN_H)
$(BUILD)/obj/rel/tests/unit/test_canmsg.o $(BUILD)/obj/asan/tests/unit/test_canmsg.o: $(CAN_GEN_H)
# the supervisor's CAN transport and the simulator's CAN mode pack and unpack frames too
$(foreach v,rel asan,$(BUILD)/obj/$(v)/host/run/tr_can.o $(BUILD)/obj/$(v)/host/sim_can.o): $(CAN_GEN_H)
