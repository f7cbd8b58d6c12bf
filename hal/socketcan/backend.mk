# hal/socketcan — Linux SocketCAN raw sockets (classic + FD, filters, error
# frames, E2E-checked receive). The only folder with Linux CAN headers.
# Linked into the host programs and unit tests; the vcan test that exercises
# it on a live bus is tests/can/tests.mk (`make can-vcan-test`).

SOCKETCAN_SRC := $(sort $(wildcard hal/socketcan/*.c))

define socketcan_variant
$(BUILD)/obj/$(1)/hal/socketcan/%.o: hal/socketcan/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_WARN) $$(VAR_CFLAGS_$(1)) $$(INC) -MMD -MP -c $$< -o $$@
endef
$(eval $(call socketcan_variant,rel))
$(eval $(call socketcan_variant,asan))

SOCKETCAN_OBJS_rel  := $(patsubst hal/socketcan/%.c,$(BUILD)/obj/rel/hal/socketcan/%.o,$(SOCKETCAN_SRC))
SOCKETCAN_OBJS_asan := $(patsubst hal/socketcan/%.c,$(BUILD)/obj/asan/hal/socketcan/%.o,$(SOCKETCAN_SRC))
HOST_EXTRA_OBJS      += $(SOCKETCAN_OBJS_rel)
HOST_EXTRA_OBJS_asan += $(SOCKETCAN_OBJS_asan)
