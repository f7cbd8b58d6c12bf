# tests/hil — hardware-in-the-loop over CAN: `weldtrack ctrl --hal can` and
# `weldtrack sim --io can` as two processes on vcan0, supervised by
# `weldtrack run --transport can` (docs/can.md, "The HIL test").
#
#   hil-can   one VM boot (or native, in a network namespace) running
#             tests/hil/hil_suite.sh: the demo helix in lockstep, the real-time
#             decision and run, the bus fault cases; then tests/hil/hil_check.py
#             on the host checks every bound and prints the lockstep run's
#             summary JSON on its own last line.

.PHONY: hil-can
hil-can: $(BUILD)/bin/weldtrack $(CANT_DIR)/cpubench
	BUILD=$(BUILD) bash tests/hil/hil_can.sh $(BUILD)

TEST_STEPS += hil-can
