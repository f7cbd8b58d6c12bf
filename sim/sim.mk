# sim/sim.mk — the simulated arm (C++17 on ODE 0.16 double precision + Eigen).
#
# Compiles sim/*.cpp (rel and ASan+UBSan variants), links them into the
# weldtrack binary and every unit test (HOST_EXTRA_OBJS), adds -lode, and the
# benchmark `make bench` runs (BENCH_STEPS += sim-bench).

SIM_SRC       := $(sort $(wildcard sim/*.cpp))
SIM_CXXFLAGS  := $(CXX_WARN) $(shell pkg-config --cflags eigen3 ode 2>/dev/null || echo -I/usr/include/eigen3)
SIM_LIBS      := $(shell pkg-config --libs ode 2>/dev/null || echo -lode)
SIM_OBJS_rel  := $(patsubst %.cpp,$(BUILD)/obj/rel/%.o,$(SIM_SRC))
SIM_OBJS_asan := $(patsubst %.cpp,$(BUILD)/obj/asan/%.o,$(SIM_SRC))

# sim.h is included by host/cmd_sim.c and the tests.
INC += -Isim

$(BUILD)/obj/rel/sim/%.o: sim/%.cpp | $(BUILD)/gen/presets.c
	@mkdir -p $(@D)
	$(CXX) $(SIM_CXXFLAGS) $(OPT) $(INC) -MMD -MP -c $< -o $@

$(BUILD)/obj/asan/sim/%.o: sim/%.cpp | $(BUILD)/gen/presets.c
	@mkdir -p $(@D)
	$(CXX) $(SIM_CXXFLAGS) -O1 -g $(SAN) $(INC) -MMD -MP -c $< -o $@

HOST_EXTRA_OBJS      += $(SIM_OBJS_rel)
HOST_EXTRA_OBJS_asan += $(SIM_OBJS_asan)
HOST_EXTRA_LIBS      += $(SIM_LIBS)

# ---------------------------------------------------------------- benchmark
# Real-time factor of lockstep simulation per preset, 1 kHz control, 0.1 ms
# physics steps (docs/sim.md lists the targets and measured numbers).
SIM_BENCH := $(BUILD)/bin/sim_bench

$(BUILD)/obj/rel/sim/bench/%.o: sim/bench/%.c | $(BUILD)/gen/presets.c
	@mkdir -p $(@D)
	$(CC) $(HOST_WARN) $(OPT) $(INC) -MMD -MP -c $< -o $@

$(SIM_BENCH): $(BUILD)/obj/rel/sim/bench/sim_bench.o $(SIM_OBJS_rel) $(BUILD)/lib/libwthost.a $(BUILD)/lib/libwtfw.a
	@mkdir -p $(@D)
	$(CXX) $(OPT) -o $@ $(BUILD)/obj/rel/sim/bench/sim_bench.o $(SIM_OBJS_rel) $(BUILD)/lib/libwthost.a $(BUILD)/lib/libwtfw.a $(SIM_LIBS) -lm -lpthread

.PHONY: sim-bench
sim-bench: $(SIM_BENCH)
	@mkdir -p $(BUILD)/bench
	$(SIM_BENCH) --json $(BUILD)/bench/sim.json

ALL_TARGETS += $(SIM_BENCH)
BENCH_STEPS += sim-bench
