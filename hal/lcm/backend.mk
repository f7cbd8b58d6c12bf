# hal/lcm/backend.mk — the LCM HAL back end of the controller process
# (hal_lcm: `weldtrack ctrl --hal lcm`), one object linked into weldtrack and
# the unit tests. The LCM protocol itself (messages, link, logs) is proto/lcm.
HAL_LCM_SRC := $(sort $(wildcard hal/lcm/*.c))
HAL_LCM_OBJS_rel  := $(call objs,rel,$(HAL_LCM_SRC))
HAL_LCM_OBJS_asan := $(call objs,asan,$(HAL_LCM_SRC))

define hal_lcm_variant
$(BUILD)/obj/$(1)/hal/lcm/%.o: hal/lcm/%.c | $(BUILD)/gen/presets.c
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_WARN) -Wconversion $$(VAR_CFLAGS_$(1)) $$(INC) -MMD -MP -c $$< -o $$@
endef
$(eval $(call hal_lcm_variant,rel))
$(eval $(call hal_lcm_variant,asan))

HOST_EXTRA_OBJS      += $(HAL_LCM_OBJS_rel)
HOST_EXTRA_OBJS_asan += $(HAL_LCM_OBJS_asan)
INC += -Ihal/lcm
