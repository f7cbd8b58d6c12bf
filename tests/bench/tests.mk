# tests/bench — benchmarks run by `make bench` (BENCH_STEPS).
#
#   bench-m4-law   the control step on the Cortex-M4F ISA under QEMU with
#                   -icount (instructions per step, against a budget)
# Uses the cross toolchain, startup and generated robot initialisers of
# hal/cortexm/backend.mk (read before this fragment).

BENCH_M4_ELF := $(BUILD)/arm/m4f/bench-law.elf
BENCH_M4_OBJS := $(BUILD)/arm/m4f/bench/bench_law_m4.o $(BUILD)/arm/m4f/hal/startup.o \
                 $(BUILD)/arm/m4f/hal/semihost.o $(BUILD)/arm/m4f/gen/robot_rtt.o \
                 $(BUILD)/arm/m4f/gen/robot_ur5.o

$(BUILD)/arm/m4f/bench/%.o: tests/bench/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_CFLAGS) -MMD -MP -c $< -o $@

$(BENCH_M4_ELF): $(BENCH_M4_OBJS) $(BUILD)/arm/m4f/libwtfw.a hal/cortexm/mps2_an386.ld
	$(ARM_CC) $(M4F_FLAGS) -nostartfiles -Wl,--gc-sections -T hal/cortexm/mps2_an386.ld -o $@ \
	  $(BENCH_M4_OBJS) $(BUILD)/arm/m4f/libwtfw.a -lm -lc -lgcc

.PHONY: bench-m4-law
bench-m4-law: $(BENCH_M4_ELF)
	@echo "== control step on Cortex-M4F (QEMU mps2-an386, -icount shift=0)"
	timeout 120 qemu-system-arm -machine mps2-an386 -nographic -monitor none -serial none \
	  -semihosting-config enable=on,target=native -icount shift=0 -kernel $< 2>&1 | tee $(BUILD)/arm/m4f/bench-law.log
	grep -q '^bench: ok' $(BUILD)/arm/m4f/bench-law.log

BENCH_STEPS += bench-m4-law
.SECONDARY: $(BUILD)/arm/gen/robot_ur5.c
