# tests/feat — the joint-feature extractor (firmware/wt_feat.h) on the
# Cortex-M4F: instructions per profile under QEMU -icount, and the results
# checked on the target.
#   make bench   bench-feat-m4f (the counts, against budgets)
#   make test    feat-m4f-check (the same image: found, root error <= 50 µm)
# Uses the cross toolchain and startup of hal/cortexm/backend.mk.
FEAT_M4F_ELF := $(BUILD)/arm/m4f/feat-bench.elf
FEAT_M4F_OBJS := $(BUILD)/arm/m4f/feat/m4f_feat.o $(BUILD)/arm/m4f/hal/startup.o $(BUILD)/arm/m4f/hal/semihost.o

$(BUILD)/arm/m4f/feat/m4f_feat.o: tests/feat/m4f_feat.c
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_CFLAGS) -Itests/feat -Isim -MMD -MP -c $< -o $@

$(FEAT_M4F_ELF): $(FEAT_M4F_OBJS) $(BUILD)/arm/m4f/libwtfw.a hal/cortexm/mps2_an386.ld
	$(ARM_CC) $(M4F_FLAGS) -nostartfiles -Wl,--gc-sections -T hal/cortexm/mps2_an386.ld -o $@ \
	  $(FEAT_M4F_OBJS) $(BUILD)/arm/m4f/libwtfw.a -lm -lc -lgcc

$(BUILD)/arm/m4f/feat-bench.log: $(FEAT_M4F_ELF)
	timeout 300 qemu-system-arm -machine mps2-an386 -nographic -monitor none -serial none \
	  -semihosting-config enable=on,target=native -icount shift=0 -kernel $< > $@.tmp 2>&1; mv $@.tmp $@

.PHONY: bench-feat-m4f feat-m4f-check
bench-feat-m4f: $(BUILD)/arm/m4f/feat-bench.log
	@cat $<
	@grep -q '^feat-m4f: correctness ok' $< && grep -q '^feat-m4f: budget ok' $<

feat-m4f-check: $(BUILD)/arm/m4f/feat-bench.log
	@grep '^feat-m4f: \(FAIL\|correctness\|.*instr\)' $<
	@grep -q '^feat-m4f: correctness ok' $<

BENCH_STEPS += bench-feat-m4f
TEST_STEPS += feat-m4f-check

-include $(BUILD)/arm/m4f/feat/m4f_feat.d
