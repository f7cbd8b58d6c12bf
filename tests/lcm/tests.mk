# tests/lcm/tests.mk — LCM integration tests (tests/lcm/run.sh), run by
# `make test` as the step lcm-tests, inside a private network namespace
# (scripts/netns-run.sh): the C test tool, the Java decoder that works like
# lcm-spy (SpyCheck), the generated Python and Java types.
include lcmtypes/lcm-env.mk

LCM_TOOL := $(BUILD)/lcm/wt_lcm_tool
$(LCM_TOOL): $(BUILD)/obj/rel/tests/lcm/wt_lcm_tool.o $(TLIB_OBJS_rel) $(HOST_EXTRA_OBJS) $(LIBS_rel)
	@mkdir -p $(@D)
	$(CXX) $(OPT) -o $@ $< $(TLIB_OBJS_rel) $(LINK_rel) $(HOST_EXTRA_LIBS) -lcmocka -lm -lpthread

SPYCHECK := $(BUILD)/lcm/spycheck/SpyCheck.class
$(SPYCHECK): tests/lcm/SpyCheck.java | $(LCM_GEN)
	@mkdir -p $(@D)
	javac -nowarn -encoding UTF-8 -cp $(LCM_JAR) -d $(@D) $<

.PHONY: lcm-tests
lcm-tests: $(LCM_TOOL) $(SPYCHECK) $(LCM_TYPES_JAR) $(LCM_PY_STAMP)
	@echo "== LCM integration tests (private network namespace)"
	BUILD=$(BUILD) VENV=$(VENV) LCM_JAR=$(abspath $(LCM_JAR)) LCM_JAVA=$(abspath $(LCM_JAVA)) LCM_BIN=$(abspath $(LCM_BIN)) \
	  scripts/netns-run.sh bash tests/lcm/run.sh

TEST_STEPS += lcm-tests

# The two-process system (tests/lcm/test_transport.sh): weldtrack run
# --transport lcm, ctrl --hal lcm, sim --io lcm, the Python supervisor
# (sup_check.py). Needs the weldtrack binary, the Python types, SpyCheck.
.PHONY: lcm-transport-tests
lcm-transport-tests: $(BUILD)/bin/weldtrack $(SPYCHECK) $(LCM_TYPES_JAR) $(LCM_PY_STAMP)
	@echo "== LCM transport tests: the controller and the simulator as two processes (private network namespace)"
	BUILD=$(BUILD) VENV=$(VENV) LCM_JAR=$(abspath $(LCM_JAR)) scripts/netns-run.sh bash tests/lcm/test_transport.sh

TEST_STEPS += lcm-transport-tests

# A controller across machines (tests/lcm/test_multihost.sh): the controller,
# the simulator and the supervisor in three network namespaces on a virtual
# bridge (TTL 1), lcm-logger in a fourth; the demo helix with the in-process
# bounds. Inside scripts/netns-run.sh: the bridge never meets the host's network.
.PHONY: lcm-multihost-test
lcm-multihost-test: $(BUILD)/bin/weldtrack $(LCM_PY_STAMP)
	@echo "== LCM across machines: three network namespaces on a bridge, lcm-logger in a fourth"
	BUILD=$(BUILD) VENV=$(VENV) LCM_BIN=$(abspath $(LCM_BIN)) scripts/netns-run.sh bash tests/lcm/test_multihost.sh

TEST_STEPS += lcm-multihost-test
