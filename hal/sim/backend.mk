# hal/sim — the in-process back end (controller + simulated arm in one
# process, lockstep). Host library linked into weldtrack and the tests.
HAL_SIM_SRC := $(sort $(wildcard hal/sim/*.c))
HAL_SIM_OBJS_rel  := $(call objs,rel,$(HAL_SIM_SRC))
HAL_SIM_OBJS_asan := $(call objs,asan,$(HAL_SIM_SRC))
INC += -Ihal/sim

$(BUILD)/obj/rel/hal/sim/%.o: hal/sim/%.c | $(BUILD)/gen/presets.c
	@mkdir -p $(@D)
	$(CC) $(HOST_WARN) -Wconversion $(VAR_CFLAGS_rel) $(INC) -Isim -MMD -MP -c $< -o $@
$(BUILD)/obj/asan/hal/sim/%.o: hal/sim/%.c | $(BUILD)/gen/presets.c
	@mkdir -p $(@D)
	$(CC) $(HOST_WARN) -Wconversion $(VAR_CFLAGS_asan) $(INC) -Isim -MMD -MP -c $< -o $@

HOST_EXTRA_OBJS      += $(HAL_SIM_OBJS_rel)
HOST_EXTRA_OBJS_asan += $(HAL_SIM_OBJS_asan)
