# hal/lcm/backend.mk — the LCM back end's host library: the message structs
# and codec (wt_lcm_msg), records <-> messages (wt_lcm_conv), the transport
# (wt_lcm_link), the log writer (wt_lcm_log) and the controller's HAL back end
# (hal_lcm), every hal/lcm/*.c, into $(BUILD)/lib/libwtlcm.a (and -asan),
# linked into weldtrack and the unit tests. Only hal/lcm/ and the generated
# lcmtypes include LCM headers.
include lcmtypes/lcm-env.mk

HAL_LCM_SRC := $(sort $(wildcard hal/lcm/*.c))
HAL_LCM_OBJS_rel  := $(call objs,rel,$(HAL_LCM_SRC))
HAL_LCM_OBJS_asan := $(call objs,asan,$(HAL_LCM_SRC))
HAL_LCM_CFLAGS := $(HOST_WARN) -Wconversion -isystem $(LCM_INC) -Ihal/lcm

$(BUILD)/obj/rel/hal/lcm/%.o: hal/lcm/%.c | $(LCM_GEN_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HAL_LCM_CFLAGS) $(VAR_CFLAGS_rel) $(INC) -MMD -MP -c $< -o $@
$(BUILD)/obj/asan/hal/lcm/%.o: hal/lcm/%.c | $(LCM_GEN_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HAL_LCM_CFLAGS) $(VAR_CFLAGS_asan) $(INC) -MMD -MP -c $< -o $@

$(BUILD)/lib/libwtlcm.a: $(HAL_LCM_OBJS_rel)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(BUILD)/lib/libwtlcm-asan.a: $(HAL_LCM_OBJS_asan)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

HOST_EXTRA_OBJS      += $(BUILD)/lib/libwtlcm.a
HOST_EXTRA_OBJS_asan += $(BUILD)/lib/libwtlcm-asan.a
INC += -Ihal/lcm
