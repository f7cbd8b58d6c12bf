# hal/cortexm — bare-metal Cortex-M back end: startup, linker script,
# semihosting console, and the firmware cross builds.
#
#   make firmware-arm   static library + linked self-test ELF for Cortex-M4F,
#                       and for Cortex-M3 (no FPU) the fixed-point library and
#                       self-test; arm-none-eabi-size of all
#   make test           also runs the ELFs under qemu-system-arm (mps2-an386,
#                       and mps2-an385 for the M3)
#   make bench          instruction counts of the fixed-point kernels (M3, M4F)

ARM_CC   := $(ARM_PREFIX)gcc
ARM_AR   := $(ARM_PREFIX)gcc-ar
ARM_SIZE := $(ARM_PREFIX)size
# The M4F images are link-time optimised: the controller is split over
# several files (wt_ctl*.c) and calls small kernels in others; -flto inlines
# across them (~6 % of the control cycle: rtt p99 6120 -> 5760 instructions,
# make bench). -ffat-lto-objects keeps ordinary code in every object and in
# libwtfw.a, so an application linking the library without LTO works as
# before (gcc-ar: the archive's LTO symbol index).
M4F_FLAGS := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -ffp-contract=fast -fno-tree-loop-distribute-patterns \
             -flto -ffat-lto-objects
ARM_CFLAGS = $(FW_WARN) -O2 -g -ffunction-sections -fdata-sections -fno-math-errno \
             -fno-common -Ifirmware -Ihal -Ihal/cortexm

# The M4F objects depend on the flags they were compiled with (a flags file
# rewritten only when they change): a build tree from before a flag change
# (e.g. -flto) is rebuilt, not linked from stale objects.
M4F_FLAGS_STAMP := $(BUILD)/arm/m4f/flags.txt
$(M4F_FLAGS_STAMP): m4f-flags-check
	@mkdir -p $(@D)
	@echo '$(M4F_FLAGS) $(ARM_CFLAGS)' | cmp -s - $@ || echo '$(M4F_FLAGS) $(ARM_CFLAGS)' > $@
.PHONY: m4f-flags-check
m4f-flags-check:

# The float core: every firmware source except the double-precision (_f64)
# host-reference instances.
FW_ARM_SRC := $(filter-out %_f64.c,$(FW_SRC))
FW_M4F_OBJS := $(patsubst firmware/%.c,$(BUILD)/arm/m4f/obj/%.o,$(FW_ARM_SRC))
CM_SRC := $(sort $(wildcard hal/cortexm/*.c))
CM_M4F_OBJS := $(patsubst hal/cortexm/%.c,$(BUILD)/arm/m4f/hal/%.o,$(CM_SRC))

# The per-cycle numeric kernels are built with -O3 (complete unrolling of
# their fixed-size loops, ~15 % fewer instructions per control cycle, make
# bench), the rest -O2. FP contraction (VFMA) is on for the M4F.
M4F_O3_SRC := wt_linalg_f32 wt_kin_f32 wt_dyn_f32 wt_dyn_closed_f32 wt_law wt_ik wt_drive wt_seam_f32 wt_torch_f32 \
              wt_travel_f32 wt_weave_f32 wt_obs wt_ctl wt_ctl_trans wt_ctl_start wt_ctl_phase wt_ctl_force \
              wt_ctl_sup wt_p2 wt_ikx_f32
$(patsubst %,$(BUILD)/arm/m4f/obj/%.o,$(M4F_O3_SRC)): M4F_OPT := -O3
$(BUILD)/arm/m4f/obj/%.o: firmware/%.c $(M4F_FLAGS_STAMP)
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_CFLAGS) $(M4F_OPT) -MMD -MP -c $< -o $@
$(BUILD)/arm/m4f/hal/%.o: hal/cortexm/%.c $(M4F_FLAGS_STAMP)
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_CFLAGS) -MMD -MP -c $< -o $@
$(BUILD)/arm/m4f/gen/%.o: $(BUILD)/arm/gen/%.c $(M4F_FLAGS_STAMP)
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

# ---------------------------------------------------------------- Cortex-M3 (fixed point)
# A drive controller without FPU runs the integer path (docs/fixed-point.md):
# the q31 kernels, plus the init-time code that builds their configs from a
# wt_robot (validation, the float FK used by the structural fit, the float
# drive config) — compiled soft-float, run once at start-up. The float
# per-cycle kernels (wt_ikx_*_f32, the float IK and dynamics of other
# modules) are NOT in the M3 library: the image carries only what it uses,
# and --gc-sections drops the unused functions of the objects it does pull
# in (checked below: no float kernel symbol in the M3 self-test image).
M3_FLAGS := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
FW_M3_KERNEL_SRC := firmware/wt_q.c firmware/wt_ikx_q31.c firmware/wt_drive_q31.c
FW_M3_INIT_SRC := firmware/wt_ikx_cfg.c firmware/wt_drive_q31_cfg.c firmware/wt_drive.c firmware/wt_robot.c \
                  firmware/wt_status.c firmware/wt_kin_f32.c firmware/wt_linalg_f32.c
FW_M3_SRC := $(FW_M3_KERNEL_SRC) $(FW_M3_INIT_SRC)
FW_M3_OBJS := $(patsubst firmware/%.c,$(BUILD)/arm/m3/obj/%.o,$(FW_M3_SRC))
FW_M3_KERNEL_OBJS := $(patsubst firmware/%.c,$(BUILD)/arm/m3/obj/%.o,$(FW_M3_KERNEL_SRC))
CM_BASE_SRC := hal/cortexm/startup.c hal/cortexm/semihost.c
FX_ROBOTS := rtt rr_planar pp_gantry

$(BUILD)/arm/m3/obj/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(M3_FLAGS) $(ARM_CFLAGS) -MMD -MP -c $< -o $@
$(BUILD)/arm/m3/hal/%.o: hal/cortexm/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(M3_FLAGS) $(ARM_CFLAGS) -MMD -MP -c $< -o $@
$(BUILD)/arm/m3/hal/fixed/%.o: hal/cortexm/fixed/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(M3_FLAGS) $(ARM_CFLAGS) -MMD -MP -c $< -o $@
$(BUILD)/arm/m4f/hal/fixed/%.o: hal/cortexm/fixed/%.c $(M4F_FLAGS_STAMP)
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_CFLAGS) -MMD -MP -c $< -o $@
$(BUILD)/arm/m3/gen/%.o: $(BUILD)/arm/gen/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(M3_FLAGS) $(ARM_CFLAGS) -c $< -o $@

$(BUILD)/arm/m3/libwtfw.a: $(FW_M3_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && $(ARM_AR) rcs $@ $^

# fixed-point self-test (and benchmark) images: $(call fx_elf,ARCH,FLAGS,MAIN,EXTRA_OBJS)
define fx_elf
$(BUILD)/arm/$(1)/weldtrack-$(3).elf: $(patsubst hal/cortexm/%.c,$(BUILD)/arm/$(1)/hal/%.o,$(CM_BASE_SRC)) \
    $(BUILD)/arm/$(1)/hal/fixed/$(3).o $(foreach r,$(FX_ROBOTS),$(BUILD)/arm/$(1)/gen/robot_$(r).o) $(4) \
    $(BUILD)/arm/$(1)/libwtfw.a hal/cortexm/mps2_an386.ld
	$$(ARM_CC) $(2) -nostartfiles -Wl,--gc-sections -Wl,-Map,$$@.map -T hal/cortexm/mps2_an386.ld -o $$@ \
	  $$(filter %.o,$$^) $(BUILD)/arm/$(1)/libwtfw.a -lm -lc -lgcc
endef
$(eval $(call fx_elf,m3,$(M3_FLAGS),selftest_fixed,))
$(eval $(call fx_elf,m4f,$(M4F_FLAGS),selftest_fixed,))
$(eval $(call fx_elf,m3,$(M3_FLAGS),minimal_fixed,))
$(eval $(call fx_elf,m3,$(M3_FLAGS),bench_fixed,$(BUILD)/arm/m3/obj/wt_ikx_f32.o))
$(eval $(call fx_elf,m4f,$(M4F_FLAGS),bench_fixed,))

M3_IMAGES := $(BUILD)/arm/m3/libwtfw.a $(BUILD)/arm/m3/weldtrack-selftest_fixed.elf \
             $(BUILD)/arm/m3/weldtrack-minimal_fixed.elf
ARM_IMAGES := $(BUILD)/arm/m4f/libwtfw.a $(BUILD)/arm/m4f/weldtrack-selftest.elf $(M3_IMAGES) \
              $(BUILD)/arm/m4f/weldtrack-selftest_fixed.elf

# The per-cycle fixed-point kernels must be integer-only: their M3 objects
# may reference nothing but other wt_ functions (no soft-float helper, no
# libm, no 64-bit division helper __aeabi_[u]ldivmod).
.PHONY: fw-m3-intonly
fw-m3-intonly: $(FW_M3_KERNEL_OBJS) $(BUILD)/arm/m3/weldtrack-selftest_fixed.elf
	@bad=0; for o in $(FW_M3_KERNEL_OBJS); do \
	  u=$$($(ARM_PREFIX)nm -u $$o | awk '{print $$NF}' | grep -v '^wt_' || true); \
	  if [ -n "$$u" ]; then echo "integer-only kernel $$o references:" $$u >&2; bad=1; fi; \
	done; \
	f=$$($(ARM_PREFIX)nm $(BUILD)/arm/m3/weldtrack-selftest_fixed.elf | awk '{print $$NF}' | grep -E '^wt_(ikx_[a-z]+_f32|drive_voltage_f32|ik_|dyn_)' || true); \
	if [ -n "$$f" ]; then echo "M3 image contains float kernels:" $$f >&2; bad=1; fi; \
	[ $$bad -eq 0 ] && echo "M3 fixed-point kernels integer-only ($(words $(FW_M3_KERNEL_OBJS)) objects: no float, libm or 64-bit division); no float kernel in the M3 image"

firmware-arm: $(ARM_IMAGES)
	$(ARM_SIZE) $(ARM_IMAGES)
	@echo "Cortex-M3 fixed-point kernels (text/data/bss per object):"
	@$(ARM_SIZE) $(FW_M3_KERNEL_OBJS)
	@echo "Cortex-M3 minimal fixed-point image (init from wt_robot + q31 IK + q31 voltage law), flash bytes by origin:"
	@scripts/arm-map-sizes.sh $(BUILD)/arm/m3/weldtrack-minimal_fixed.elf.map
	NM=$(ARM_PREFIX)nm scripts/check-fw-symbols.sh $(FW_M4F_OBJS) $(FW_M3_OBJS)
	$(MAKE) --no-print-directory fw-m3-intonly

QEMU_ARM := qemu-system-arm -machine mps2-an386 -nographic -monitor none -serial none \
            -semihosting-config enable=on,target=native

.PHONY: arm-selftest
arm-selftest: $(BUILD)/arm/m4f/weldtrack-selftest.elf
	@echo "== Cortex-M4F self-test under $(word 1,$(QEMU_ARM)) (mps2-an386)"
	timeout 60 $(QEMU_ARM) -kernel $< 2>&1 | tee $(BUILD)/arm/m4f/selftest.log
	grep -q '^selftest: ok' $(BUILD)/arm/m4f/selftest.log

TEST_STEPS += arm-selftest

QEMU_ARM_M3 := qemu-system-arm -machine mps2-an385 -nographic -monitor none -serial none \
               -semihosting-config enable=on,target=native

.PHONY: arm-selftest-fixed
arm-selftest-fixed: $(BUILD)/arm/m3/weldtrack-selftest_fixed.elf $(BUILD)/arm/m4f/weldtrack-selftest_fixed.elf \
                    $(BUILD)/arm/m3/weldtrack-minimal_fixed.elf
	@echo "== fixed-point self-test, Cortex-M3 (no FPU) under qemu-system-arm (mps2-an385)"
	timeout 120 $(QEMU_ARM_M3) -kernel $(BUILD)/arm/m3/weldtrack-selftest_fixed.elf 2>&1 | tee $(BUILD)/arm/m3/selftest_fixed.log
	grep -q '^selftest-fixed: ok' $(BUILD)/arm/m3/selftest_fixed.log
	@echo "== fixed-point self-test, Cortex-M4F under qemu-system-arm (mps2-an386)"
	timeout 120 $(QEMU_ARM) -kernel $(BUILD)/arm/m4f/weldtrack-selftest_fixed.elf 2>&1 | tee $(BUILD)/arm/m4f/selftest_fixed.log
	grep -q '^selftest-fixed: ok' $(BUILD)/arm/m4f/selftest_fixed.log
	@echo "== minimal fixed-point image, Cortex-M3 (exit status)"
	timeout 60 $(QEMU_ARM_M3) -kernel $(BUILD)/arm/m3/weldtrack-minimal_fixed.elf

TEST_STEPS += arm-selftest-fixed

# Instruction counts (bench_fixed.c explains the method): -icount shift=0
# makes the virtual clock 1 ns per instruction, SysTick at 25 MHz counts
# one tick per 40 instructions.
.PHONY: arm-bench-fixed
arm-bench-fixed: $(BUILD)/arm/m3/weldtrack-bench_fixed.elf $(BUILD)/arm/m4f/weldtrack-bench_fixed.elf
	@echo "== fixed-point benchmark (instructions, QEMU -icount shift=0): Cortex-M3 (mps2-an385)"
	timeout 300 $(QEMU_ARM_M3) -icount shift=0 -kernel $(BUILD)/arm/m3/weldtrack-bench_fixed.elf 2>&1 | tee $(BUILD)/arm/m3/bench_fixed.log
	grep -q '^bench: done' $(BUILD)/arm/m3/bench_fixed.log
	@echo "== Cortex-M4F (mps2-an386)"
	timeout 300 $(QEMU_ARM) -icount shift=0 -kernel $(BUILD)/arm/m4f/weldtrack-bench_fixed.elf 2>&1 | tee $(BUILD)/arm/m4f/bench_fixed.log
	grep -q '^bench: done' $(BUILD)/arm/m4f/bench_fixed.log

BENCH_STEPS += arm-bench-fixed

-include $(shell find $(BUILD)/arm -name '*.d' 2>/dev/null)
.SECONDARY: $(BUILD)/arm/gen/robot_rtt.c $(foreach r,$(FX_ROBOTS),$(BUILD)/arm/gen/robot_$(r).c)

# ---------------------------------------------------------------- the control cycle on the M4F
# bench-ctl: wt_ctl_step in closed loop with the loopback plant (hal_cortexm.h),
# instruction counts per cycle under -icount (make bench), and a pass/fail
# check of the weld on target (make test: arm-ctl-check).
$(BUILD)/arm/m4f/hal/ctl/%.o: hal/cortexm/ctl/%.c $(M4F_FLAGS_STAMP)
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_CFLAGS) -Ihal -MMD -MP -c $< -o $@
$(BUILD)/arm/m4f/weldtrack-bench-ctl.elf: $(patsubst hal/cortexm/%.c,$(BUILD)/arm/m4f/hal/%.o,$(CM_BASE_SRC) hal/cortexm/hal_cortexm.c) \
    $(BUILD)/arm/m4f/hal/ctl/bench_ctl.o $(BUILD)/arm/m4f/gen/robot_rtt.o $(BUILD)/arm/m4f/gen/robot_ur5.o \
    $(BUILD)/arm/m4f/libwtfw.a hal/cortexm/mps2_an386.ld
	$(ARM_CC) $(M4F_FLAGS) -nostartfiles -Wl,--gc-sections -Wl,-Map,$@.map -T hal/cortexm/mps2_an386.ld -o $@ \
	  $(filter %.o,$^) $(BUILD)/arm/m4f/libwtfw.a -lm -lc -lgcc
.SECONDARY: $(BUILD)/arm/gen/robot_ur5.c

# One run gives both the counts (bench-ctl.log) and, through the profiling
# plugin (tests/bench/qemu_prof.c), the instructions and calls per function
# and weld cycle of each run (bench-ctl.prof); the gates in
# hal/cortexm/ctl/gates.txt hold both (tests/bench/check_gates.py).
QEMU_PROF_SO := $(BUILD)/bench/qemu_prof.so
$(QEMU_PROF_SO): tests/bench/qemu_prof.c
	@mkdir -p $(@D)
	$(CC) -std=c11 -O2 -Wall -Wextra -Werror -shared -fPIC -fvisibility=hidden -o $@ $<

CTL_PROF_RUNS := prof_on_rtt:prof_on_ur5:prof_on_rtt_10khz:prof_on_ur5_10khz:prof_on_rtt_setpoint:prof_on_rtt_ik:prof_on_rtt_law:prof_on_ur5_setpoint:prof_on_ur5_ik:prof_on_ur5_law
$(BUILD)/arm/m4f/bench-ctl.log: $(BUILD)/arm/m4f/weldtrack-bench-ctl.elf $(QEMU_PROF_SO)
	@echo "== the control cycle on the Cortex-M4F (QEMU mps2-an386, -icount shift=0: instructions)"
	$(ARM_PREFIX)nm -S -n $< > $(BUILD)/arm/m4f/bench-ctl.nm
	timeout 300 $(QEMU_ARM) -icount shift=0 -kernel $< \
	  -plugin $(QEMU_PROF_SO),syms=$(BUILD)/arm/m4f/bench-ctl.nm,on=$(CTL_PROF_RUNS),off=prof_off,per=wt_ctl_step,out=$(BUILD)/arm/m4f/bench-ctl.prof \
	  > $@.tmp 2>&1; rc=$$?; cat $@.tmp; mv $@.tmp $@; [ $$rc -eq 0 ]

.PHONY: arm-bench-ctl arm-ctl-check prof-m4f
arm-bench-ctl arm-ctl-check: $(BUILD)/arm/m4f/bench-ctl.log
	@grep -q '^bench-ctl: ok' $<
	$(PYTHON) tests/bench/check_gates.py hal/cortexm/ctl/gates.txt $< $(BUILD)/arm/m4f/bench-ctl.prof

# Where the instructions go: the top of each run's profile (per weld cycle).
prof-m4f: $(BUILD)/arm/m4f/bench-ctl.log
	@awk '/^qemu_prof section/{n=0} {if (n++ < 28) print}' $(BUILD)/arm/m4f/bench-ctl.prof

ARM_IMAGES += $(BUILD)/arm/m4f/weldtrack-bench-ctl.elf
# (the firmware-arm rule above expanded ARM_IMAGES already: its recipe sizes
# this image, so it must be a prerequisite too, or a clean build fails)
firmware-arm: $(BUILD)/arm/m4f/weldtrack-bench-ctl.elf
TEST_STEPS += arm-ctl-check
BENCH_STEPS += arm-bench-ctl

# ---------------------------------------------------------------- the float cycle on the Cortex-M3
# The whole float controller compiled soft-float for a Cortex-M3 and run by
# the same bench (300 weld cycles of rtt and ur5 at 1 kHz): the per-stage
# table of what an M3 would spend without the fixed-point path (make bench:
# arm-bench-ctl-m3, build/bench/results.json m3_instr.*.float_soft). Not a
# product image: the M3 product runs the q31 kernels (above).
FW_M3F_OBJS := $(patsubst firmware/%.c,$(BUILD)/arm/m3/fobj/%.o,$(FW_ARM_SRC))
$(patsubst %,$(BUILD)/arm/m3/fobj/%.o,$(M4F_O3_SRC)): M3F_OPT := -O3
$(BUILD)/arm/m3/fobj/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(M3_FLAGS) $(ARM_CFLAGS) $(M3F_OPT) -MMD -MP -c $< -o $@
$(BUILD)/arm/m3/libwtfw-float.a: $(FW_M3F_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && $(ARM_AR) rcs $@ $^
$(BUILD)/arm/m3/hal/ctl/bench_ctl.o: hal/cortexm/ctl/bench_ctl.c
	@mkdir -p $(@D)
	$(ARM_CC) $(M3_FLAGS) $(ARM_CFLAGS) -Ihal -DBENCH_NREC=300 -DBENCH_RUNS=3u -MMD -MP -c $< -o $@
$(BUILD)/arm/m3/weldtrack-bench-ctl.elf: $(patsubst hal/cortexm/%.c,$(BUILD)/arm/m3/hal/%.o,$(CM_BASE_SRC) hal/cortexm/hal_cortexm.c) \
    $(BUILD)/arm/m3/hal/ctl/bench_ctl.o $(BUILD)/arm/m3/gen/robot_rtt.o $(BUILD)/arm/m3/gen/robot_ur5.o \
    $(BUILD)/arm/m3/libwtfw-float.a hal/cortexm/mps2_an386.ld
	$(ARM_CC) $(M3_FLAGS) -nostartfiles -Wl,--gc-sections -T hal/cortexm/mps2_an386.ld -o $@ \
	  $(filter %.o,$^) $(BUILD)/arm/m3/libwtfw-float.a -lm -lc -lgcc

.PHONY: arm-bench-ctl-m3
arm-bench-ctl-m3: $(BUILD)/arm/m3/weldtrack-bench-ctl.elf
	@echo "== the float control cycle on a Cortex-M3, soft float (QEMU mps2-an385, -icount shift=0)"
	timeout 900 $(QEMU_ARM_M3) -icount shift=0 -kernel $< > $(BUILD)/arm/m3/bench-ctl.log 2>&1; rc=$$?; \
	  cat $(BUILD)/arm/m3/bench-ctl.log; [ $$rc -eq 0 ] && grep -q '^bench-ctl: ok' $(BUILD)/arm/m3/bench-ctl.log

BENCH_STEPS += arm-bench-ctl-m3
-include $(shell find $(BUILD)/arm/m3/fobj -name '*.d' 2>/dev/null)
