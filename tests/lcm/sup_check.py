#!/usr/bin/env python3
"""The two-process system seen from outside, with the Python lcm bindings and
the lcm-gen Python types ($WT_LCM_PY, build/gen/python): an independent
supervisor and log reader for tests/lcm/test_transport.sh.

  sup_check.py log FILE [--state S] [--reason R] [--text T] [--ack-start] [--every-channel]
      Every event of a `weldtrack run --log` file decodes with the type of
      its channel; at least one ctrl_status_t has state S / reason R (and
      reason_text containing T) when given; --ack-start: that status
      acknowledges the run's START (last_cmd_seq >= the START's seq);
      --every-channel: all six channels are in the log, none with a seq gap.
      Prints the message counts and the seq gaps per channel.

  sup_check.py cmds URL
      Drive a lockstep `weldtrack ctrl --hal lcm --robot rr_planar
      --heartbeat-timeout 0.5` + `weldtrack sim --io lcm` pair: ENABLE and
      START sent back to back (both must be handled: TRACKING, last_cmd_seq
      2), STOP (-> READY), a START with a bad key (READY, BAD_JOB, the key
      named), an unreachable START (READY, UNREACHABLE, the point named),
      a START of speed 0 (the field named), a corrupted job (refused by its
      CRC, never started), DISABLE, START while DISABLED (REJECTED), ENABLE,
      heartbeats withheld (FAULT, HEARTBEAT_TIMEOUT), CLEAR_FAULT (DISABLED).

  sup_check.py realtime URL
      A `--realtime` pair: free-running joint states (cmd_seq 0) at the
      control rate, ENABLE -> READY, the controller gets most samples.

Exit 0 if every check passed, 1 otherwise (each failure printed).
"""
import os
import select
import sys
import time

sys.path.insert(0, os.environ.get("WT_LCM_PY", "build/gen/python"))
import lcm  # noqa: E402
import weldtrack  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import jobmsg  # noqa: E402

S = weldtrack.ctrl_status_t
C = weldtrack.ctrl_cmd_t
TYPES = {
    "WELDTRACK_JOINT_STATE": weldtrack.joint_state_t,
    "WELDTRACK_MOTOR_CMD": weldtrack.motor_cmd_t,
    "WELDTRACK_CTRL_CMD": weldtrack.ctrl_cmd_t,
    "WELDTRACK_CTRL_STATUS": weldtrack.ctrl_status_t,
    "WELDTRACK_SETPOINT": weldtrack.setpoint_t,
    "WELDTRACK_HEARTBEAT": weldtrack.heartbeat_t,
}
STATE = {S.STATE_DISABLED: "DISABLED", S.STATE_READY: "READY", S.STATE_TRACKING: "TRACKING",
         S.STATE_STOPPING: "STOPPING", S.STATE_QUICK_STOP: "QUICK_STOP", S.STATE_FAULT: "FAULT"}

fails = 0


def check(ok, what):
    global fails
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        fails += 1
    return ok


# ---------------------------------------------------------------- log
def cmd_log(path, args):
    want_state = want_reason = want_text = None
    ack = every = False
    i = 0
    while i < len(args):
        if args[i] == "--state":
            want_state = int(args[i + 1]); i += 2
        elif args[i] == "--reason":
            want_reason = int(args[i + 1]); i += 2
        elif args[i] == "--text":
            want_text = args[i + 1]; i += 2
        elif args[i] == "--ack-start":
            ack = True; i += 1
        elif args[i] == "--every-channel":
            every = True; i += 1
        else:
            raise SystemExit(f"unknown option {args[i]}")
    counts, last_seq, gaps, bad = {}, {}, {}, 0
    statuses, start_seq = [], None
    for ev in lcm.EventLog(path, "r"):
        if ev.channel in ("WT_TEST_PROBE", "LCM_SELF_TEST"):  # a test's probe of lcm-logger; LCM's own (udpm, TTL > 0)
            continue
        t = TYPES.get(ev.channel)
        if t is None:
            print(f"log: event on a channel not weldtrack's: {ev.channel}")
            bad += 1
            continue
        try:
            m = t.decode(ev.data)
        except ValueError as e:
            print(f"log: {ev.channel}: does not decode: {e}")
            bad += 1
            continue
        counts[ev.channel] = counts.get(ev.channel, 0) + 1
        if ev.channel in last_seq and m.seq != last_seq[ev.channel] + 1:
            gaps[ev.channel] = gaps.get(ev.channel, 0) + 1
        last_seq[ev.channel] = m.seq
        if ev.channel == "WELDTRACK_CTRL_STATUS":
            statuses.append(m)
        if ev.channel == "WELDTRACK_CTRL_CMD" and m.cmd == C.START and start_seq is None:
            start_seq = m.seq
    check(bad == 0 and counts, f"every event of {os.path.basename(path)} decodes with the Python types: "
          + ", ".join(f"{k[10:].lower()} {v}" for k, v in sorted(counts.items()))
          + (f"; seq gaps {gaps}" if gaps else "; no seq gaps"))
    if every:
        check(set(counts) == set(TYPES), f"... every weldtrack channel is in it ({len(counts)} of {len(TYPES)})")
    match = [s for s in statuses
             if (want_state is None or s.state == want_state)
             and (want_reason is None or s.reason == want_reason)
             and (want_text is None or want_text in s.reason_text)]
    if want_state is not None or want_reason is not None or want_text is not None:
        desc = f"state {STATE.get(want_state, want_state)} reason {want_reason} text {want_text!r}"
        if check(bool(match), f"a ctrl_status_t with {desc}" +
                 (f": {match[0].reason_text!r}" if match else f" (saw {len(statuses)} statuses)")):
            if ack:
                check(start_seq is not None and match[0].last_cmd_seq >= start_seq,
                      f"... it acknowledges the START (seq {start_seq}): last_cmd_seq {match[0].last_cmd_seq}")
    return 1 if fails else 0


# ---------------------------------------------------------------- live
class Sup:
    def __init__(self, url):
        self.lc = lcm.LCM(url)
        self.st, self.js = [], []
        self.seq = 0
        self.lc.subscribe("WELDTRACK_CTRL_STATUS", lambda c, d: self.st.append(S.decode(d)))
        self.lc.subscribe("WELDTRACK_JOINT_STATE", lambda c, d: self.js.append(weldtrack.joint_state_t.decode(d)))
        self.beat = True
        self.next_beat = 0.0

    def send(self, cmd, seam="", speed=0.0, job=None):
        """A command; START carries a job message made by tests/lcm/jobmsg.py
        (an encoder written apart from the C codec the controller decodes with),
        or the bytes given."""
        m = C()
        self.seq += 1
        m.utime = int(time.time() * 1e6)
        m.seq, m.cmd = self.seq, cmd
        m.job = job if job is not None else jobmsg.encode(seam, speed=speed) if cmd == C.START else b""
        m.job_size = len(m.job)
        self.lc.publish("WELDTRACK_CTRL_CMD", m.encode())
        return self.seq

    def spin(self, t):
        end = time.monotonic() + t
        while time.monotonic() < end:
            now = time.monotonic()
            if self.beat and now >= self.next_beat:
                h = weldtrack.heartbeat_t()
                h.seq = int(now * 10)
                h.sender, h.period_us, h.timeout_us = "sup_check.py", 100000, 500000
                self.lc.publish("WELDTRACK_HEARTBEAT", h.encode())
                self.next_beat = now + 0.1
            r, _, _ = select.select([self.lc.fileno()], [], [], 0.01)
            if r:
                self.lc.handle()

    def wait(self, pred, timeout):
        """Spin until a status satisfies pred (checked on every new status)."""
        end = time.monotonic() + timeout
        k = len(self.st)
        while time.monotonic() < end:
            self.spin(0.02)
            for s in self.st[k:]:
                if pred(s):
                    return s
            k = len(self.st)
        return None


def show(s):
    return "no status" if s is None else (
        f"{STATE.get(s.state, s.state)} phase {s.phase} reason {s.reason} {s.reason_text!r} "
        f"last_cmd_seq {s.last_cmd_seq}")


def cmd_cmds(url):
    sp = Sup(url)
    s = sp.wait(lambda s: s.state == S.STATE_DISABLED, 10)
    sp.spin(0.2)
    check(s is not None and sp.js, f"the controller publishes its status (DISABLED) and the plant answers: {show(s)}, "
          f"{len(sp.js)} joint states")
    check(all(j.cmd_seq > 0 for j in sp.js), "lockstep: every joint state answers a motor command (cmd_seq > 0)")
    # ENABLE + START back to back: both delivered, in order
    sp.send(C.ENABLE)
    k = sp.send(C.START, "line A=0,0,0 B=0.02,0,0", 0.01)
    s = sp.wait(lambda s: s.last_cmd_seq >= k, 5)
    check(s is not None and s.state == S.STATE_TRACKING,
          f"ENABLE and START back to back: both handled, TRACKING: {show(s)}")
    k = sp.send(C.STOP)
    s = sp.wait(lambda s: s.last_cmd_seq >= k and s.state == S.STATE_READY, 10)
    check(s is not None and s.reason == S.REASON_STOP_CMD, f"STOP: back to READY: {show(s)}")
    # refusals before the firmware sees the job
    k = sp.send(C.START, "helix R=-1", 0.01)
    s = sp.wait(lambda s: s.last_cmd_seq >= k, 5)
    check(s is not None and s.state == S.STATE_READY and s.reason == S.REASON_BAD_JOB and "R=-1" in s.reason_text,
          f"START with a bad key: refused, READY, the key named: {show(s)}")
    k = sp.send(C.START, "line A=0,0,0 B=0.02,0,0 origin=3,0,0", 0.01)
    s = sp.wait(lambda s: s.last_cmd_seq >= k, 5)
    check(s is not None and s.state == S.STATE_READY and s.reason == S.REASON_UNREACHABLE
          and "unreachable: seam point s = 0.0000 m" in s.reason_text,
          f"START of an unreachable seam: refused, READY, the point named: {show(s)}")
    k = sp.send(C.START, "line A=0,0,0 B=0.02,0,0", 0)
    s = sp.wait(lambda s: s.last_cmd_seq >= k, 5)
    check(s is not None and s.state == S.STATE_READY and s.reason == S.REASON_BAD_JOB and "TRAVEL v_m_s = 0" in s.reason_text,
          f"START at speed 0: refused, the field named: {show(s)}")
    # a corrupted job (one bit of the travel speed flipped): refused by its CRC, never started
    bad = bytearray(jobmsg.encode("line A=0,0,0 B=0.02,0,0", speed=0.01))
    bad[len(bad) // 2] ^= 0x08
    k = sp.send(C.START, job=bytes(bad))
    s = sp.wait(lambda s: s.last_cmd_seq >= k, 5)
    check(s is not None and s.state == S.STATE_READY and s.reason == S.REASON_BAD_JOB and "CRC mismatch" in s.reason_text,
          f"START with a corrupted job: refused by the CRC, READY: {show(s)}")
    sp.spin(0.3)
    check(all(x.state == S.STATE_READY for x in sp.st[-10:]), "... and never started: READY throughout")
    k = sp.send(C.DISABLE)
    s = sp.wait(lambda s: s.last_cmd_seq >= k, 5)
    check(s is not None and s.state == S.STATE_DISABLED, f"DISABLE: {show(s)}")
    k = sp.send(C.START, "line A=0,0,0 B=0.02,0,0", 0.01)
    s = sp.wait(lambda s: s.last_cmd_seq >= k, 5)
    check(s is not None and s.state == S.STATE_DISABLED and s.reason == S.REASON_REJECTED,
          f"START while DISABLED: rejected by the controller: {show(s)}")
    # the heartbeat watchdog (ctrl --heartbeat-timeout 0.5, wall time)
    k = sp.send(C.ENABLE)
    s = sp.wait(lambda s: s.last_cmd_seq >= k and s.state == S.STATE_READY, 5)
    check(s is not None, f"ENABLE again: {show(s)}")
    sp.beat = False
    t0 = time.monotonic()
    s = sp.wait(lambda s: s.state == S.STATE_FAULT, 5)
    dt = time.monotonic() - t0
    check(s is not None and s.reason == S.REASON_HEARTBEAT_TIMEOUT and dt < 2.0,
          f"no heartbeats: FAULT after {dt:.2f} s of wall time: {show(s)}")
    sp.beat = True
    k = sp.send(C.CLEAR_FAULT)
    s = sp.wait(lambda s: s.last_cmd_seq >= k, 5)
    check(s is not None and s.state == S.STATE_DISABLED, f"CLEAR_FAULT: {show(s)}")
    check(s is not None and s.lockstep_timeouts == 0 and s.joint_state_lost == 0,
          f"no lockstep timeouts, no joint state lost: {s.lockstep_timeouts if s else '-'}, "
          f"{s.joint_state_lost if s else '-'}")
    return 1 if fails else 0


def cmd_realtime(url):
    sp = Sup(url)
    s = sp.wait(lambda s: s.state == S.STATE_DISABLED, 10)
    n0, t0 = len(sp.js), time.monotonic()
    sp.spin(1.0)
    rate = (len(sp.js) - n0) / (time.monotonic() - t0)
    # a wall-clock rate: the bound is wide, so that a loaded 2-core machine
    # (several VMs at once have measured 416 Hz) passes; what is asserted is
    # that the plant free-runs on its own clock (cmd_seq 0) near 1 kHz
    check(sp.js and all(j.cmd_seq == 0 for j in sp.js) and 100 < rate < 1300,
          f"free-running joint states (cmd_seq 0) at {rate:.0f} Hz (1 kHz nominal; 10-130 % for a loaded machine)")
    k = sp.send(C.ENABLE)
    s = sp.wait(lambda s: s.last_cmd_seq >= k and s.state == S.STATE_READY, 5)
    check(s is not None, f"ENABLE: {show(s)}")
    sp.spin(0.5)
    s = sp.st[-1] if sp.st else None
    # two free-running 1 kHz clocks: a cycle sees no new sample when the
    # phases slip (< 2 % on a quiet machine). On a loaded machine the plant
    # can stall beyond the controller's 20 ms sensor watchdog: then FAULT
    # with exactly that reason is the designed reaction, and nothing else is
    ready = s is not None and s.state == S.STATE_READY and s.sensor_missing < 0.5 * s.cycles
    watchdog = s is not None and s.state == S.STATE_FAULT and s.reason == 1  # WT_R_SENSOR_TIMEOUT
    check(ready or watchdog,
          f"the controller got {s.cycles - s.sensor_missing if s else 0} samples in {s.cycles if s else 0} cycles: "
          f"{'still READY' if ready else 'FAULT by the sensor watchdog (the plant stalled: a loaded machine)' if watchdog else show(s)}")
    return 1 if fails else 0


def main(argv):
    if len(argv) >= 3 and argv[1] == "log":
        return cmd_log(argv[2], argv[3:])
    if len(argv) == 3 and argv[1] == "cmds":
        return cmd_cmds(argv[2])
    if len(argv) == 3 and argv[1] == "realtime":
        return cmd_realtime(argv[2])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
