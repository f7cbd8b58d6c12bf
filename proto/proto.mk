# proto/ — the protocol code shared by the HAL back ends, the simulator's I/O
# modes and the supervisor (docs/architecture.md), one folder per protocol:
#
#   proto/common  protocol-neutral: the job message codec (wt_jobmsg), the
#                 reason texts, the host clocks, duration histograms
#   proto/lcm     LCM: the message structs and codec (wt_lcm_msg), records <->
#                 messages (wt_lcm_conv), the link (wt_lcm_link), log files
#                 (wt_lcm_log); the only code that includes LCM's headers
#   proto/can     CAN: the messages in physical units (wt_canmsg, over the
#                 DBC's generated codec) and the SocketCAN raw socket
#                 (wt_socketcan: the only Linux CAN headers)
#
# All three go into one static library, $(BUILD)/lib/libwtproto.a (and
# -asan), linked after the host code and the HAL back ends, before the
# firmware. Nothing here includes host/ or hal/<backend>/ (scripts/check-includes.py).
include lcmtypes/lcm-env.mk

PROTO_SRC := $(sort $(wildcard proto/common/*.c proto/lcm/*.c proto/can/*.c))
PROTO_CFLAGS := $(HOST_WARN) -Wconversion
INC += -Iproto/common -Iproto/lcm -Iproto/can -Iproto

define proto_variant
$(BUILD)/obj/$(1)/proto/%.o: proto/%.c | $(BUILD)/gen/presets.c $(LCM_GEN_STAMP) $(CAN_GEN_H)
	@mkdir -p $$(@D)
	$$(CC) $$(PROTO_CFLAGS) $$(VAR_CFLAGS_$(1)) $$(INC) -MMD -MP -c $$< -o $$@
$(BUILD)/obj/$(1)/proto/lcm/%.o: PROTO_CFLAGS += -isystem $(LCM_INC)
$(BUILD)/lib/libwtproto$(2).a: $$(call objs,$(1),$(PROTO_SRC))
	@mkdir -p $$(@D)
	rm -f $$@ && ar rcs $$@ $$^
endef
$(eval $(call proto_variant,rel,))
$(eval $(call proto_variant,asan,-asan))

HOST_EXTRA_OBJS      += $(BUILD)/lib/libwtproto.a
HOST_EXTRA_OBJS_asan += $(BUILD)/lib/libwtproto-asan.a
