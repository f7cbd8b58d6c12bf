# hal/cortexm — bare-metal Cortex-M back end: startup, linker script,
# semihosting console, and the firmware cross builds.
#
#   make firmware-arm   static library + linked self-test ELF for Cortex-M4F,
#                       arm-none-eabi-size of both
#   make test           also runs the ELF under qemu-system-arm (mps2-an386)

ARM_CC   := $(ARM_PREFIX)gcc
ARM_AR   := $(ARM_PREFIX)ar
ARM_SIZE := $(ARM_PREFIX)size
M4F_FLAGS := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
ARM_CFLAGS = $(FW_WARN) -O2 -g -ffunction-sections -fdata-sections -ffreestanding \
             -fno-common -Ifirmware -Ihal/cortexm

# The float core: every firmware source except the double-precision (_f64)
# host-reference instances.
FW_ARM_SRC := $(filter-out %_f64.c,$(FW_SRC))
FW_M4F_OBJS := $(patsubst firmware/%.c,$(BUILD)/arm/m4f/obj/%.o,$(FW_ARM_SRC))
CM_SRC := $(sort $(wildcard hal/cortexm/*.c))
CM_M4F_OBJS := $(patsubst hal/cortexm/%.c,$(BUILD)/arm/m4f/hal/%.o,$(CM_SRC))

$(BUILD)/arm/m4f/obj/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_CFLAGS) -MMD -MP -c $< -o $@
$(BUILD)/arm/m4f/hal/%.o: hal/cortexm/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_CFLAGS) -MMD -MP -c $< -o $@
$(BUILD)/arm/m4f/gen/%.o: $(BUILD)/arm/gen/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_CFLAGS) -c $< -o $@

# Robot models as const initialisers, generated from robots/*.robot by the
# host tool (the firmware never parses).
$(BUILD)/arm/gen/robot_%.c: robots/%.robot $(BUILD)/bin/weldtrack
	@mkdir -p $(@D)
	$(BUILD)/bin/weldtrack robot --robot-file $< --emit-c wt_robot_$* > $@.tmp && mv $@.tmp $@

$(BUILD)/arm/m4f/libwtfw.a: $(FW_M4F_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && $(ARM_AR) rcs $@ $^

$(BUILD)/arm/m4f/weldtrack-selftest.elf: $(CM_M4F_OBJS) $(BUILD)/arm/m4f/gen/robot_rtt.o $(BUILD)/arm/m4f/libwtfw.a hal/cortexm/mps2_an386.ld
	$(ARM_CC) $(M4F_FLAGS) -nostartfiles -Wl,--gc-sections -Wl,-Map,$@.map \
	  -T hal/cortexm/mps2_an386.ld -o $@ $(CM_M4F_OBJS) $(BUILD)/arm/m4f/gen/robot_rtt.o \
	  $(BUILD)/arm/m4f/libwtfw.a -lm -lc -lgcc

ARM_IMAGES := $(BUILD)/arm/m4f/libwtfw.a $(BUILD)/arm/m4f/weldtrack-selftest.elf

firmware-arm: $(ARM_IMAGES)
	$(ARM_SIZE) $(ARM_IMAGES)
	NM=$(ARM_PREFIX)nm scripts/check-fw-symbols.sh $(FW_M4F_OBJS)

QEMU_ARM := qemu-system-arm -machine mps2-an386 -nographic -monitor none -serial none \
            -semihosting-config enable=on,target=native

.PHONY: arm-selftest
arm-selftest: $(BUILD)/arm/m4f/weldtrack-selftest.elf
	@echo "== Cortex-M4F self-test under $(word 1,$(QEMU_ARM)) (mps2-an386)"
	timeout 60 $(QEMU_ARM) -kernel $< 2>&1 | tee $(BUILD)/arm/m4f/selftest.log
	grep -q '^selftest: ok' $(BUILD)/arm/m4f/selftest.log

TEST_STEPS += arm-selftest

-include $(shell find $(BUILD)/arm -name '*.d' 2>/dev/null)
.SECONDARY: $(BUILD)/arm/gen/robot_rtt.c
