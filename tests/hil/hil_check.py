#!/usr/bin/env python3
"""hil_check.py OUT — judge the HIL runs tests/hil/hil_suite.sh left in OUT.

Every bound is stated where it is checked, with its reason. The last line
printed is the lockstep helix run's summary JSON (what `weldtrack run --json`
printed), unchanged.
"""
import json
import math
import os
import sys

PERIOD_US = 1000.0
T = 1e-3
# The controller's sensor watchdog (wt_ctl_default_cfg: sensor_timeout_s =
# 20 ms) faults at the first cycle whose last valid sample is MORE than 20 ms
# old, i.e. 21 periods after it: 20 cycles after the first sample that did
# not arrive (docs/can.md, "Fault reactions").
SENSOR_TIMEOUT_CYCLES = 20

fails = 0
checks = 0


def check(ok, what, detail=""):
    global fails, checks
    checks += 1
    if not ok:
        fails += 1
        print(f"FAIL: {what}" + (f" -- {detail}" if detail else ""))
    else:
        print(f"ok:   {what}")


def kv(path):
    d = {}
    try:
        for line in open(path):
            p = line.split()
            if len(p) >= 2:
                d[p[0]] = p[1]
    except OSError:
        pass
    return d


def num(d, k, default=math.nan):
    try:
        return float(d[k])
    except (KeyError, ValueError):
        return default


def load(out, name):
    """(summary json or None, ctrl stats, sim stats, bus)"""
    j = None
    try:
        with open(os.path.join(out, name + ".json")) as f:
            txt = f.read().strip()
        j = json.loads(txt) if txt else None
    except (OSError, ValueError):
        j = None
    d = os.path.join(out, name)
    return j, kv(os.path.join(d, "ctrl.stats")), kv(os.path.join(d, "sim.stats")), kv(os.path.join(d, "bus.txt"))


def rt_possible(sim_p99_us, ctrl_p99_us, wake_p99_us, period_us=PERIOD_US):
    """The real-time decision rule (docs/can.md): each process must wake up
    and finish its period's work within HALF the period at the 99th
    percentile — the other half is the margin for the tail beyond p99 (a 10 s
    run at 1 kHz has 100 periods above its p99) and for the frames' transfer."""
    h = 0.5 * period_us
    return sim_p99_us + wake_p99_us <= h and ctrl_p99_us + wake_p99_us <= h


def check_saddle(out):
    """The demo's ur5 saddle with its torch at 45 deg and a weave, over CAN FD:
    the job went over the bus whole (the controller's log shows the torch and
    the weave it received) and is welded within the in-process run's bounds
    (tests/cli/test_run.sh: RMS <= 0.1 mm, max <= 0.3 mm, speed within 1 %,
    orientation max < 0.01 rad)."""
    j, cs, ss, bus = load(out, "saddle")
    p = os.path.join(out, "saddle_duration.txt")
    dur = open(p).read().strip() if os.path.exists(p) else "?"
    print(f"== lockstep over CAN FD: the ur5 saddle, torch 45 deg, weave ({'the whole seam' if dur == 'full' else 'its first ' + dur + ' s'})")
    check(j is not None, "saddle: a summary was printed")
    if not j:
        return
    want = "completed" if dur == "full" else "stopped"
    check(j["status"] == want and j["faults"] == [], f"saddle: status {want}, no faults", f"{j['status']} {j['reason']} {j['faults']}")
    check(j["transport"] == "can" and bus.get("fd") == "1", "saddle: over CAN FD", f"fd {bus.get('fd')}")
    log = ""
    try:
        log = open(os.path.join(out, "saddle", "ctrl.log")).read()
    except OSError:
        pass
    check("saddle, 0.3197 m at 10.0 mm/s, torch work 45.0 deg travel 0.0 deg, weave sine 1.00 mm 1.00 Hz" in log,
          "saddle: the controller received the whole job (seam, speed, torch angles, weave) over the bus",
          next((l for l in log.splitlines() if "job slot" in l), "no job line in ctrl.log"))
    check(bus.get("job_status") == "READY", "saddle: the job transfer acknowledged READY",
          f"{bus.get('job_bytes')} bytes, {bus.get('job_segments')} segments, {bus.get('job_sent')} sent, status {bus.get('job_status')}")
    ok = all(isinstance(j.get(k), (int, float)) for k in ("pos_err_rms_m", "pos_err_max_m", "speed_err_rel", "ori_err_max_rad"))
    check(ok, "saddle: the weld was measured", str({k: j.get(k) for k in ("pos_err_rms_m", "speed_err_rel")}))
    if not ok:
        return
    check(j["pos_err_rms_m"] <= 1e-4, "saddle: position error RMS <= 0.1 mm", f"{j['pos_err_rms_m'] * 1e3:.4f} mm")
    check(j["pos_err_max_m"] <= 3e-4, "saddle: position error max <= 0.3 mm", f"{j['pos_err_max_m'] * 1e3:.4f} mm")
    check(j["speed_err_rel"] <= 0.01, "saddle: travel speed within 1 %", f"{j['speed_err_rel'] * 100:.3f} %")
    check(j["ori_err_max_rad"] < 0.01, "saddle: orientation error max < 0.01 rad", f"{j['ori_err_max_rad'] * 1e3:.3f} mrad")
    if dur != "full":
        check(j["weld_time_s"] > float(dur) - 7.0, f"saddle: welds for all but the approach (< 7 s) of {dur} s", f"{j['weld_time_s']} s")
    check(num(bus, "e2e_frame_errors_total") == 0, "saddle: zero E2E frame errors", bus.get("e2e_frame_errors_total", "?"))
    check(num(bus, "pairing_mismatches", 1) == 0, "saddle: every cycle's truth is the sample it used", bus.get("pairing_mismatches", "?"))
    print(f"   tracking: RMS {j['pos_err_rms_m'] * 1e3:.4f} mm, max {j['pos_err_max_m'] * 1e3:.4f} mm, "
          f"orientation max {j['ori_err_max_rad'] * 1e3:.3f} mrad, speed {j['speed_err_rel'] * 100:.3f} %, weld {j['weld_time_s']:.2f} s "
          f"of {j['sim_time_s']:.2f} s simulated in {j['wall_time_s']:.1f} s wall; the job: {bus.get('job_bytes')} bytes in "
          f"{bus.get('job_segments')} JobDataFD segments")


def main(out):
    path = open(os.path.join(out, "path.txt")).read().strip() if os.path.exists(os.path.join(out, "path.txt")) else "?"
    print(f"hil-can: path {path} ({'a virtme-ng VM under QEMU TCG' if path == 'vm' else 'native vcan in a network namespace' if path == 'native' else 'unknown'})")

    # the rule itself, on numbers either side of it (so a broken rule cannot hide)
    check(rt_possible(60, 10, 100) and not rt_possible(450, 10, 100) and not rt_possible(60, 450, 100),
          "real-time rule: 60+100 us possible, 450+100 us (sim or controller) not")

    # ------------------------------------------------------------ lockstep
    j, cs, ss, bus = load(out, "lockstep")
    dur = open(os.path.join(out, "lockstep_duration.txt")).read().strip() if os.path.exists(
        os.path.join(out, "lockstep_duration.txt")) else "?"
    print(f"== lockstep over CAN: the demo helix ({'the whole seam' if dur == 'full' else 'its first ' + dur + ' s'})")
    check(j is not None, "lockstep: a summary was printed")
    if j:
        want = ("completed",) if dur == "full" else ("stopped",)
        check(j["status"] in want and j["faults"] == [], f"lockstep: status {want[0]}, no faults",
              f"{j['status']} {j['reason']} {j['faults']}")
        # the bounds of the in-process acceptance test (tests/cli/test_run.sh)
        check(j["pos_err_rms_m"] <= 1e-4, "lockstep: position error RMS <= 0.1 mm", f"{j['pos_err_rms_m'] * 1e3:.4f} mm")
        check(j["pos_err_max_m"] <= 3e-4, "lockstep: position error max <= 0.3 mm", f"{j['pos_err_max_m'] * 1e3:.4f} mm")
        check(j["speed_err_rel"] <= 0.01, "lockstep: travel speed within 1 %", f"{j['speed_err_rel'] * 100:.3f} %")
        if dur == "full":
            check(j["weld_time_s"] > 60, "lockstep: welds the whole 0.63 m at 10 mm/s", f"{j['weld_time_s']} s")
        else:
            # the weld starts after the approach and the arc-start dwell (< 1.5 s on this seam)
            check(j["weld_time_s"] > float(dur) - 1.5, f"lockstep: welds for all but the first 1.5 s of {dur} s",
                  f"{j['weld_time_s']} s")
        print(f"   tracking: RMS {j['pos_err_rms_m'] * 1e3:.4f} mm, max {j['pos_err_max_m'] * 1e3:.4f} mm, "
              f"speed {j['speed_err_rel'] * 100:.3f} %, weld {j['weld_time_s']:.2f} s of {j['sim_time_s']:.2f} s simulated "
              f"in {j['wall_time_s']:.1f} s wall ({j['sim_time_s'] / j['wall_time_s']:.3f}x real time)")
    check(num(bus, "e2e_frame_errors_total") == 0, "lockstep: zero E2E frame errors (controller, simulator, supervisor)",
          f"ctrl {bus.get('ctrl_e2e_frame_errors')}, sim {bus.get('sim_e2e_frame_errors')}, sup {bus.get('sup_e2e_frame_errors')}")
    check(num(cs, "e2e_no_data", 1) <= num(cs, "lockstep_timeouts", 0) * 3,  # at most each of the 3 joints per timeout
          "lockstep: every NO_DATA is a lockstep timeout's", f"no-data {cs.get('e2e_no_data')}, timeouts {cs.get('lockstep_timeouts')}")
    check(num(cs, "sample_gaps", 1) <= num(cs, "lockstep_timeouts", 0),
          "lockstep: no missing sample but after a timeout", f"gaps {cs.get('sample_gaps')}, timeouts {cs.get('lockstep_timeouts')}")
    # a lockstep timeout (100 ms of wall time without the plant's answer: a starved VM) leaves that
    # cycle without its sample, so its record pairs with the truth before: at most one per timeout
    check(num(bus, "pairing_mismatches", 1) <= num(cs, "lockstep_timeouts", 0),
          "lockstep: every cycle's truth is the sample it used (same time), but after a timeout",
          f"mismatches {bus.get('pairing_mismatches', '?')}, timeouts {cs.get('lockstep_timeouts')}")
    cyc = f"{j['cycle_us_p50']:.1f}/{j['cycle_us_p99']:.1f}/{j['cycle_us_max']:.1f}" if j else "?"
    print(f"   platform: sim step p50/p99/max {ss.get('step_us_p50')}/{ss.get('step_us_p99')}/{ss.get('step_us_max')} us, "
          f"controller cycle p50/p99/max {cyc} us, "
          f"overruns of the 1 ms budget {cs.get('overruns')} (counted, not latched, in lockstep), "
          f"lockstep timeouts {cs.get('lockstep_timeouts')}")

    # ------------------------------------------------------------ the ur5 saddle, the whole job over CAN FD
    check_saddle(out)

    # ------------------------------------------------------------ real time
    print("== real time at 1 kHz")
    dec = kv(os.path.join(out, "rt_decision.txt"))
    S, C, Wl = num(dec, "sim_step_us_p99"), num(dec, "ctrl_cycle_us_p99"), num(dec, "wake_late_us_p99")
    verdict = dec.get("verdict", "undecided")
    check(verdict in ("possible", "impossible"), "real time: the decision was made from measurements", verdict)
    if verdict in ("possible", "impossible"):
        check((verdict == "possible") == rt_possible(S, C, Wl), "real time: the guest applied the rule as written",
              f"{S} {C} {Wl} -> {verdict}")
    rj, rcs, rss, rbus = load(out, "rt")
    margin_sim = PERIOD_US - S - Wl
    margin_ctl = PERIOD_US - C - Wl
    print(f"   measured on this platform ({path}): sim step p99 {S:.0f} us, controller cycle p99 {C:.0f} us, "
          f"1 ms wake-up lateness p99 {Wl:.0f} us; margin left in the 1000 us period: sim {margin_sim:.0f} us, "
          f"controller {margin_ctl:.0f} us")
    if verdict == "possible":
        check(rj is not None and rj["status"] == "stopped" and rj["faults"] == [], "real time: 10 s at 1 kHz, stopped, no faults",
              rj and f"{rj['status']} {rj['faults']}")
        # the design, not zero outliers: isolated overruns and isolated bad or
        # late frames are tolerated (deadline_n in a row, E2E window and K);
        # what must not happen is a fault, a tripped watchdog, a slow cycle
        check(rj is not None and not any("deadline" in f for f in rj["faults"]) and
              num(rcs, "e2e_tripped_mask", 1) == 0 and num(rss, "e2e_tripped", 1) == 0,
              "real time: no deadline fault, no E2E watchdog tripped",
              f"faults {rj and rj['faults']}, tripped ctrl {rcs.get('e2e_tripped_mask')} sim {rss.get('e2e_tripped')}")
        check(rj is not None and rj["cycle_us_p99"] < 0.5 * PERIOD_US, "real time: controller cycle p99 below half the period",
              rj and f"{rj['cycle_us_p99']} us")
        print(f"   isolated (tolerated): deadline misses {rj and rj['deadline_misses']} (ctrl overruns "
              f"{rbus.get('ctrl_overruns')}, ctrl missed periods {rbus.get('ctrl_rt_missed_periods')}, sim missed periods "
              f"{rbus.get('sim_rt_missed_periods')}); E2E frame errors {rbus.get('e2e_frame_errors_total')}, overdue "
              f"joint frames {rcs.get('e2e_no_data')}")
        check(rj is not None and rj["sim_time_s"] >= 9.9, "real time: ran the 10 s", rj and str(rj["sim_time_s"]))
    else:
        print("   " + "!" * 76)
        print(f"   !!! REAL-TIME SUBTEST NOT POSSIBLE ON THIS PLATFORM ({path}):")
        if S + Wl > 0.5 * PERIOD_US:
            print(f"   !!!   sim step p99 {S:.0f} us + wake-up p99 {Wl:.0f} us > {0.5 * PERIOD_US:.0f} us (half the 1000 us period)")
        if C + Wl > 0.5 * PERIOD_US:
            print(f"   !!!   controller cycle p99 {C:.0f} us + wake-up p99 {Wl:.0f} us > {0.5 * PERIOD_US:.0f} us")
        print("   !!! the real-time assertions (no fault, no E2E trip, cycle p99 over 10 s) are NOT enforced here;")
        print("   !!! they are where the rule holds (native vcan, a KVM guest). Nothing was loosened.")
        print("   " + "!" * 76)
        check(rj is not None, "real time (informational): the run started, ended and was torn down", "no summary")
        if rj:
            # frame integrity, not timing: where real time is impossible frames fall overdue
            # (NO_DATA, watchdog trips), but none arrives corrupted
            check(num(rbus, "e2e_frame_errors_total", 1) == 0, "real time (informational): zero E2E frame errors even so",
                  rbus.get("e2e_frame_errors_total"))
            print(f"   informational 2 s run: {rj['status']} ({rj['reason']}); deadline misses {rj['deadline_misses']} "
                  f"(ctrl overruns {rbus.get('ctrl_overruns')}, ctrl missed periods {rbus.get('ctrl_rt_missed_periods')}, "
                  f"sim missed periods {rbus.get('sim_rt_missed_periods')}), sim step p99 {rss.get('step_us_p99')} us, "
                  f"controller wake-up lateness p99 {rcs.get('rt_late_us_p99')} us, overdue joint frames "
                  f"{rcs.get('e2e_no_data')}")

    # ------------------------------------------------------------ faults
    print("== bus faults (injected by the simulator; the reaction in control cycles)")
    j, cs, ss, bus = load(out, "nonfatal")
    # joint 1: a flip at 1.0 s, 3 flips from 1.25 s; joint 2: a repeat at 1.1 s;
    # joint 3: a counter jump at 1.2 s, 2 flips from 1.3 s (E2E: max_delta 3, K 5)
    check(j is not None and j["status"] == "stopped" and j["faults"] == [],
          "flipped bits, a repeated frame, a counter jump, 2 and 3 bad in a row: no fault, the weld goes on",
          j and f"{j['status']} {j['faults']}")
    check(num(cs, "e2e_js1_repeated") == 1 and num(cs, "e2e_js1_lost") == 1,
          "repeated frame (joint 2): REPEATED, not applied; the next OK with 1 lost",
          f"repeated {cs.get('e2e_js1_repeated')}, lost {cs.get('e2e_js1_lost')}")
    # joint 1: 1 flip -> WRONG_CRC, the next OK with 1 lost; 3 flips -> WRONG_CRC x3,
    # the next good frame's delta is 4 > 3: WRONG_SEQUENCE, resync, then OK (no loss counted)
    check(num(cs, "e2e_js0_wrong-crc") == 4 and num(cs, "e2e_js0_wrong-sequence") == 1 and num(cs, "e2e_js0_lost") == 1,
          "flipped bit (joint 1): WRONG_CRC, next OK (1 lost); 3 in a row: WRONG_CRC x3 + WRONG_SEQUENCE (delta 4), resync",
          f"wrong-crc {cs.get('e2e_js0_wrong-crc')}, wrong-seq {cs.get('e2e_js0_wrong-sequence')}, lost {cs.get('e2e_js0_lost')}")
    # joint 3: the jump -> WRONG_SEQUENCE, resync, next OK; 2 flips -> WRONG_CRC x2, the next OK with delta 3 (2 lost)
    check(num(cs, "e2e_js2_wrong-sequence") == 1 and num(cs, "e2e_js2_wrong-crc") == 2 and num(cs, "e2e_js2_lost") == 2,
          "counter jump (joint 3): WRONG_SEQUENCE, resync; 2 in a row: WRONG_CRC x2, the next OK (delta 3, 2 lost)",
          f"wrong-seq {cs.get('e2e_js2_wrong-sequence')}, wrong-crc {cs.get('e2e_js2_wrong-crc')}, lost {cs.get('e2e_js2_lost')}")
    # samples missing: 1 + 1 + 1 + 4 + 2
    check(num(cs, "sample_gaps") == 9 and num(cs, "e2e_frame_errors") == 9 and num(cs, "e2e_tripped_mask") == 0,
          "each bad frame costs exactly its sample (9 gaps, 9 frame errors), no watchdog trip",
          f"gaps {cs.get('sample_gaps')}, errors {cs.get('e2e_frame_errors')}, tripped {cs.get('e2e_tripped_mask')}")

    j, cs, ss, bus = load(out, "krow")
    check(j is not None and j["status"] == "fault", "4 corrupted frames in a row on joint 2: FAULT", j and j["status"])
    check(num(cs, "e2e_js1_wrong-crc") == 4 and num(cs, "e2e_js1_wrong-sequence") == 1 and int(num(cs, "e2e_tripped_mask", 0)) & 4,
          "... 4 WRONG_CRC, then the next frame WRONG_SEQUENCE (delta 5 > 3): K = 5 bad in a row trip the watchdog",
          f"wrong-crc {cs.get('e2e_js1_wrong-crc')}, wrong-seq {cs.get('e2e_js1_wrong-sequence')}, mask {cs.get('e2e_tripped_mask')}")
    check(num(bus, "reaction_cycles") == SENSOR_TIMEOUT_CYCLES,
          f"... no valid sample from the first bad frame on: sensor watchdog FAULT {SENSOR_TIMEOUT_CYCLES} cycles later",
          f"{bus.get('reaction_cycles')} cycles (fault at {bus.get('fault_t_s')} s, injected at {bus.get('inject0_t_s')} s)")
    check(j is not None and any("E2E watchdog tripped on JointState1" in f for f in j["faults"]) and
          any("sensor watchdog" in f for f in j["faults"]),
          "... Fault frames: the E2E trip (PROTOCOL) and the sensor watchdog (ENCODER)", j and str(j["faults"]))

    j, cs, ss, bus = load(out, "silent")
    check(j is not None and j["status"] == "fault", "a silent simulator: FAULT", j and j["status"])
    check(num(bus, "reaction_cycles") == SENSOR_TIMEOUT_CYCLES,
          f"... sensor watchdog FAULT {SENSOR_TIMEOUT_CYCLES} cycles after the first missing sample",
          f"{bus.get('reaction_cycles')} cycles; lockstep timeouts {cs.get('lockstep_timeouts')}")
    check(j is not None and any("no-data" in f for f in j["faults"]) and any("sensor watchdog" in f for f in j["faults"]),
          "... Fault frames: E2E NO_DATA trips and the sensor watchdog", j and str(j["faults"]))

    for name, code in (("busoff", "CAN_BUS_OFF"), ("passive", "CAN_ERROR_PASSIVE")):
        j, cs, ss, bus = load(out, name)
        check(j is not None and j["status"] == "fault" and num(bus, "reaction_cycles") == 0,
              f"{name} error frame: FAULT in the cycle that received it (0 cycles)",
              j and f"{j['status']}, {bus.get('reaction_cycles')} cycles")
        check(j is not None and any(code in f for f in j["faults"]), f"... Fault frame {code}", j and str(j["faults"]))

    print(f"hil-can: {checks - fails} passed, {fails} failed")
    lj = os.path.join(out, "lockstep.json")
    if os.path.exists(lj) and open(lj).read().strip():
        print(open(lj).read().strip())
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "build/hil-out"))
