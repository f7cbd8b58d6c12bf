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

# ---------------------------------------------------------------- weldtrack beside Orocos KDL (host)
# kdl_bench: FK, Jacobian, dynamics, cold and warm IK against KDL, and the
# host control cycle in process (tests/bench/kdl_bench.cpp explains the method).
KDL_BENCH := $(BUILD)/bench/kdl_bench
$(KDL_BENCH): $(BUILD)/obj/rel/tests/bench/kdl_bench.o $(BUILD)/lib/libwthost.a $(BUILD)/lib/libwtfw.a $(HOST_EXTRA_OBJS)
	@mkdir -p $(@D)
	$(CXX) $(OPT) -o $@ $< -Wl,--start-group $(HOST_EXTRA_OBJS) $(LIBS_rel) -Wl,--end-group $(HOST_EXTRA_LIBS) $(KDL_LIBS) -lm -lpthread

.PHONY: bench-kdl
bench-kdl: $(KDL_BENCH)
	@mkdir -p $(BUILD)/bench
	$(KDL_BENCH) --json $(BUILD)/bench/kdl.json

BENCH_STEPS += bench-kdl

# ---------------------------------------------------------------- build/bench/results.json
# The numbers of every benchmark above in one file (a contract: its keys are
# listed in tests/bench/results.py). Runs last: it needs the others' outputs.
.PHONY: bench-results
bench-results: bench-kdl sim-bench arm-bench-ctl arm-bench-fixed arm-bench-ctl-m3
	$(PYTHON) tests/bench/results.py --out $(BUILD)/bench/results.json --kdl $(BUILD)/bench/kdl.json \
	  --sim $(BUILD)/bench/sim.json --m4f $(BUILD)/arm/m4f/bench-ctl.log --m3 $(BUILD)/arm/m3/bench_fixed.log \
	  --m3-float $(BUILD)/arm/m3/bench-ctl.log

BENCH_STEPS += bench-results
