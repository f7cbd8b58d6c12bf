# tests/can — the CAN protocol's tests (make test runs all four steps):
#
#   can-codec-test     the firmware codec (cantools-generated C, wt_cansig,
#                      wt_e2e) agrees with cantools in Python, both directions
#   can-busload-test   the bus-load formulas against bit-exact stuffed frames;
#                      docs/can.md's generated tables match the DBC, loads <= 60 %
#   can-vcan-run-test  scripts/vcan-run.sh fails loudly when it cannot get vcan
#   can-vcan-test      the socket layer on live vcan (classic + FD), cansend
#                      injection, candump | cantools decode, CPU/timer bench:
#                      one VM boot (or native, in a network namespace)

CANT_DIR := $(BUILD)/tests/can
CANT_LIBS := $(BUILD)/lib/libwthost.a $(BUILD)/lib/libwtproto.a $(BUILD)/lib/libwtfw.a
CANT_SUPPORT := $(BUILD)/obj/rel/tests/support/wt_test.o

$(BUILD)/obj/rel/tests/can/codec_probe.o $(BUILD)/obj/rel/tests/can/test_socketcan.o \
$(BUILD)/obj/rel/tests/can/cpubench.o: $(CAN_GEN_H)

$(BUILD)/obj/rel/tests/can/wt_can_probe_tab.o: $(BUILD)/gen/wt_can_probe_tab.c $(CAN_GEN_H) tests/can/codec_probe.h
	@mkdir -p $(@D)
	$(CC) $(HOST_WARN) $(OPT) $(INC) -c $< -o $@

$(CANT_DIR)/codec_probe: $(BUILD)/obj/rel/tests/can/codec_probe.o $(BUILD)/obj/rel/tests/can/wt_can_probe_tab.o \
                         $(CAN_OBJS_rel) $(CANT_SUPPORT) $(CANT_LIBS)
	@mkdir -p $(@D)
	$(CC) $(OPT) -o $@ $^ -lcmocka -lm

$(CANT_DIR)/test_socketcan: $(BUILD)/obj/rel/tests/can/test_socketcan.o $(BUILD)/obj/rel/tests/can/wt_can_probe_tab.o \
                            $(CAN_OBJS_rel) $(CANT_SUPPORT) $(CANT_LIBS)
	@mkdir -p $(@D)
	$(CC) $(OPT) -o $@ $^ -lcmocka -lm

$(CANT_DIR)/cpubench: $(BUILD)/obj/rel/tests/can/cpubench.o $(CAN_OBJS_rel) $(CANT_LIBS)
	@mkdir -p $(@D)
	$(CC) $(OPT) -o $@ $^ -lm

# The probe and test objects include codec_probe.h from here.
$(BUILD)/obj/rel/tests/can/%.o: INC += -Itests/can

ALL_TARGETS += $(CANT_DIR)/codec_probe $(CANT_DIR)/test_socketcan $(CANT_DIR)/cpubench

.PHONY: can-codec-test can-busload-test can-vcan-run-test can-vcan-test
can-codec-test: $(CANT_DIR)/codec_probe
	$(CAN_PY) tests/can/test_codec.py $(CANT_DIR)/codec_probe

can-busload-test:
	$(CAN_PY) tests/can/test_busload.py

can-vcan-run-test:
	bash tests/can/test_vcan_run.sh

can-vcan-test: $(CANT_DIR)/test_socketcan $(CANT_DIR)/cpubench
	BUILD=$(BUILD) VENV=$(VENV) bash tests/can/vcan_test.sh $(BUILD)

TEST_STEPS += can-codec-test can-busload-test can-vcan-run-test can-vcan-test
