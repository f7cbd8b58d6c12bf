# proto/ — the protocol code shared by the HAL back ends, the simulator's I/O
# modes and the supervisor (docs/architecture.md): one folder per protocol,
# plus proto/common (protocol-neutral: clocks, histograms, reason texts).
# Each folder is one static library, linked after the host code and the HAL
# back ends and before the firmware (nothing here includes host/ or hal/<backend>/).

PROTO_COMMON_SRC := $(sort $(wildcard proto/common/*.c))
PROTO_CFLAGS := $(HOST_WARN) -Wconversion
INC += -Iproto/common

define proto_variant
$(BUILD)/obj/$(1)/proto/%.o: proto/%.c | $(BUILD)/gen/presets.c
	@mkdir -p $$(@D)
	$$(CC) $$(PROTO_CFLAGS) $$(VAR_CFLAGS_$(1)) $$(INC) -MMD -MP -c $$< -o $$@
endef
$(eval $(call proto_variant,rel))
$(eval $(call proto_variant,asan))

$(BUILD)/lib/libwtproto.a: $(call objs,rel,$(PROTO_COMMON_SRC))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(BUILD)/lib/libwtproto-asan.a: $(call objs,asan,$(PROTO_COMMON_SRC))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

HOST_EXTRA_OBJS      += $(BUILD)/lib/libwtproto.a
HOST_EXTRA_OBJS_asan += $(BUILD)/lib/libwtproto-asan.a
