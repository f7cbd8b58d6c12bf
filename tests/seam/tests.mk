# tests/seam — seam benchmarks and the on-target check of the f32 seam path.
#   make bench   bench-seam (host ns per call) and bench-seam-m4f (Cortex-M4F
#                instruction counts per call under QEMU -icount, against budgets)
#   make test    seam-m4f-check: the same image, its on-target correctness checks
SEAM_BENCH_HOST := $(BUILD)/bench/bench_seam
SEAM_M4F_ELF := $(BUILD)/arm/m4f/seam-bench.elf

$(SEAM_BENCH_HOST): tests/seam/bench_seam.c $(BUILD)/lib/libwthost.a $(BUILD)/lib/libwtfw.a
	@mkdir -p $(@D)
	$(CC) $(HOST_WARN) $(OPT) $(INC) $< $(BUILD)/lib/libwthost.a $(BUILD)/lib/libwtfw.a -lm -o $@

$(BUILD)/arm/m4f/seam/m4f_bench.o: tests/seam/m4f_bench.c
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_CFLAGS) -MMD -MP -c $< -o $@

$(SEAM_M4F_ELF): $(BUILD)/arm/m4f/seam/m4f_bench.o $(BUILD)/arm/m4f/hal/startup.o $(BUILD)/arm/m4f/hal/semihost.o \
                 $(BUILD)/arm/m4f/libwtfw.a hal/cortexm/mps2_an386.ld
	$(ARM_CC) $(M4F_FLAGS) -nostartfiles -Wl,--gc-sections -T hal/cortexm/mps2_an386.ld -o $@ \
	  $(BUILD)/arm/m4f/seam/m4f_bench.o $(BUILD)/arm/m4f/hal/startup.o $(BUILD)/arm/m4f/hal/semihost.o \
	  $(BUILD)/arm/m4f/libwtfw.a -lm -lc -lgcc

SEAM_QEMU := qemu-system-arm -machine mps2-an386 -nographic -monitor none -serial none \
             -semihosting-config enable=on,target=native -icount shift=0

.PHONY: bench-seam bench-seam-m4f seam-m4f-check
bench-seam: $(SEAM_BENCH_HOST)
	$(SEAM_BENCH_HOST)

$(BUILD)/arm/m4f/seam-bench.log: $(SEAM_M4F_ELF)
	timeout 120 $(SEAM_QEMU) -kernel $< > $@.tmp 2>&1; mv $@.tmp $@

bench-seam-m4f: $(BUILD)/arm/m4f/seam-bench.log
	@cat $<
	@grep -q '^seam-m4f: correctness ok' $< && grep -q '^seam-m4f: budget ok' $<

seam-m4f-check: $(BUILD)/arm/m4f/seam-bench.log
	@grep '^seam-m4f: \(FAIL\|correctness\)' $<
	@grep -q '^seam-m4f: correctness ok' $<

BENCH_STEPS += bench-seam bench-seam-m4f
TEST_STEPS += seam-m4f-check

-include $(BUILD)/arm/m4f/seam/m4f_bench.d
