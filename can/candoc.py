#!/usr/bin/env python3
"""candoc.py — bus load and frame table computed FROM can/weldtrack.dbc.

  candoc.py busload [DBC]            print the bus-load tables (markdown)
  candoc.py frames [DBC]             print the frame table (markdown)
  candoc.py check DOC [DBC]          exit 1 if DOC's generated blocks differ from
                                     what the DBC gives now, or a bus is over 60 %
  candoc.py update DOC [DBC]         rewrite DOC's generated blocks

Generated blocks in DOC sit between `<!-- candoc:NAME -->` and
`<!-- candoc:end -->` (NAME: frames, busload), so docs/can.md cannot drift
from the DBC: `make test` runs `check`.

Which frames are on which bus comes from the DBC too: a robot with N joints
has the frames whose WtMinJoints <= N <= WtMaxJoints; if any of them needs
CAN FD (VFrameFormat StandardCAN_FD) the bus is CAN FD at Baudrate /
BaudrateCANFD and every frame goes FD with bit-rate switch, else classic CAN
at Baudrate. Frame rates: 1000 / GenMsgCycleTime, or for event frames
1000 / GenMsgDelayTime (the minimum gap: the worst case).

Worst-case frame lengths, 11-bit IDs (derivation in docs/can.md):
  classic:  47 + 8n + floor((34 + 8n - 1) / 4)                          bits
  FD:       nominal 17 + 4 + 13 = 34 bits, plus at the data rate
            1 + 4 + 8n + (floor((22 + 8n - 1) / 4) - 4) + 4 + CRC + FSB
            CRC = 17 (n <= 16) or 21, FSB = 1 + floor((4 + CRC - 1) / 4)
"""
import math
import os
import re
import sys

LIMIT = 0.60  # the brief's bus-load ceiling
ROBOTS = (("rtt", 3), ("ur5", 6))  # the two buses docs/can.md argues


def classic_bits(n):
    return 47 + 8 * n + (34 + 8 * n - 1) // 4


def fd_bits(n):
    """(nominal-rate bits, data-rate bits) of a worst-case FD frame with BRS."""
    crc = 17 if n <= 16 else 21
    fsb = 1 + (4 + crc - 1) // 4
    arb_stuff = (17 - 1) // 4
    dyn_stuff = (22 + 8 * n - 1) // 4
    nominal = 17 + arb_stuff + 13
    data = 1 + 4 + 8 * n + (dyn_stuff - arb_stuff) + 4 + crc + fsb
    return nominal, data


def fd_len(nbytes):
    return next(x for x in (0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64) if x >= nbytes)


def load_db(path):
    import cantools
    return cantools.database.load_file(path, strict=True)


def attr(db, m, name):
    a = m.dbc.attributes.get(name)
    return a.value if a is not None else db.dbc.attribute_definitions[name].default_value


def bus_attr(db, name):
    a = db.dbc.attributes.get(name)
    return a.value if a is not None else db.dbc.attribute_definitions[name].default_value


def rate_hz(db, m):
    if m.cycle_time:
        return 1000.0 / m.cycle_time
    return 1000.0 / attr(db, m, "GenMsgDelayTime")


def bus(db, joints, data_rate=None):
    """Frames on the bus of a robot with `joints` joints, and the load."""
    msgs = [m for m in db.messages if attr(db, m, "WtMinJoints") <= joints <= attr(db, m, "WtMaxJoints")]
    fd = any(m.is_fd for m in msgs)
    f_nom = float(bus_attr(db, "Baudrate"))
    f_data = float(data_rate or bus_attr(db, "BaudrateCANFD"))
    rows = []
    for m in msgs:
        r = rate_hz(db, m)
        if fd:
            nb, db_ = fd_bits(m.length)
            t = nb / f_nom + db_ / f_data
            bits = f"{nb} + {db_}"
        else:
            t = classic_bits(m.length) / f_nom
            bits = str(classic_bits(m.length))
        rows.append((m, bits, r, t, r * t))
    return {"fd": fd, "f_nom": f_nom, "f_data": f_data, "rows": rows, "load": sum(x[4] for x in rows)}


def min_data_rate(db, joints, limit=LIMIT):
    """Lowest FD data bit rate that keeps the bus at or under the limit."""
    b = bus(db, joints)
    a = sum(r * fd_bits(m.length)[0] / b["f_nom"] for m, _, r, _, _ in b["rows"])
    c = sum(r * fd_bits(m.length)[1] for m, _, r, _, _ in b["rows"])
    return c / (limit - a)


def packed_alternative(db, joints, f_data):
    """Load if the joint states of all joints were ONE packed FD frame
    (hypothetical, not in the DBC): E2E header 12 bits + the JointState0
    payload bits per joint."""
    js = db.get_message_by_name("JointState0")
    payload = sum(s.length for s in js.signals if s.name not in ("Crc", "Alive"))
    n = fd_len(math.ceil((12 + joints * payload) / 8))
    b = bus(db, joints, f_data)
    rate = rate_hz(db, js)
    others = sum(x[4] for x in b["rows"] if not x[0].name.startswith("JointState"))
    nb, d = fd_bits(n)
    return n, others + rate * (nb / b["f_nom"] + d / f_data)


def mbit(x):
    return f"{x / 1e6:g} Mbit/s"


def busload_md(db):
    out = []
    for name, joints in ROBOTS:
        b = bus(db, joints)
        kind = (f"CAN FD, {mbit(b['f_nom'])} nominal / {mbit(b['f_data'])} data, every frame FD with BRS"
                if b["fd"] else f"classic CAN, {mbit(b['f_nom'])}")
        out += [f"**{name}** ({joints} joints): {kind}", "",
                "| frame | bytes | worst-case bits" + (" (nominal + data)" if b["fd"] else "") +
                " | µs | rate /s | load |", "|---|---:|---:|---:|---:|---:|"]
        for m, bits, r, t, ld in b["rows"]:
            ev = " (event, min gap)" if not m.cycle_time else ""
            out.append(f"| {m.name} | {m.length} | {bits} | {t * 1e6:.1f} | {r:g}{ev} | {ld * 100:.2f} % |")
        out += [f"| **total** | | | | | **{b['load'] * 100:.1f} %** |", ""]
        if b["fd"]:
            fmin = min_data_rate(db, joints)
            out.append(f"- lowest data bit rate for ≤ {LIMIT * 100:.0f} %: {fmin / 1e6:.2f} Mbit/s")
            for f in (2e6, b["f_data"]):
                n, ld = packed_alternative(db, joints, f)
                lb = bus(db, joints, f)["load"]
                out.append(f"- at {mbit(f)} data: per-joint frames {lb * 100:.1f} %, "
                           f"one packed {n}-byte joint frame instead (hypothetical) {ld * 100:.1f} %")
            out.append("")
    return "\n".join(out).rstrip() + "\n"


def frames_md(db):
    out = ["| ID | frame | from → to | bytes | rate | signals (start\\|bits, scale, unit) |",
           "|---|---|---|---:|---|---|"]
    for m in db.messages:
        rate = f"{m.cycle_time} ms" if m.cycle_time else f"event, ≥ {attr(db, m, 'GenMsgDelayTime')} ms apart"
        fd = " FD" if m.is_fd else ""
        sigs = []
        for s in m.signals:
            t = f"{s.name} {s.start}\\|{s.length}{'s' if s.is_signed else ''}"
            if s.scale != 1 or s.offset:
                t += f" ×{s.scale:g}" + (f"{s.offset:+g}" if s.offset else "")
            if s.unit:
                t += f" {s.unit}"
            sigs.append(t)
        to = ", ".join(sorted({r for s in m.signals for r in s.receivers}))
        out.append(f"| 0x{m.frame_id:03X} | {m.name} | {', '.join(m.senders)} → {to} | {m.length}{fd} | {rate} | "
                   + "; ".join(sigs) + " |")
    return "\n".join(out) + "\n"


BLOCK = re.compile(r"(<!-- candoc:(\w+) -->\n)(.*?)(<!-- candoc:end -->)", re.S)


def render(doc_text, db):
    gen = {"frames": frames_md(db), "busload": busload_md(db)}

    def sub(mo):
        if mo.group(2) not in gen:
            raise SystemExit(f"candoc: unknown block {mo.group(2)}")
        return mo.group(1) + gen[mo.group(2)] + mo.group(4)

    return BLOCK.sub(sub, doc_text), {x[1] for x in BLOCK.findall(doc_text)}


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    if not argv or argv[0] not in ("busload", "frames", "check", "update"):
        sys.stderr.write(__doc__)
        return 2
    cmd = argv[0]
    if cmd in ("busload", "frames"):
        db = load_db(argv[1] if len(argv) > 1 else os.path.join(here, "weldtrack.dbc"))
        sys.stdout.write(busload_md(db) if cmd == "busload" else frames_md(db))
        return 0
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    doc = argv[1]
    db = load_db(argv[2] if len(argv) > 2 else os.path.join(here, "weldtrack.dbc"))
    text = open(doc, encoding="utf-8").read()
    new, names = render(text, db)
    if names != {"frames", "busload"}:
        sys.stderr.write(f"candoc: {doc} must hold the blocks frames and busload (has {sorted(names)})\n")
        return 1
    if cmd == "update":
        if new != text:
            open(doc, "w", encoding="utf-8").write(new)
        print(f"candoc: {doc} {'updated' if new != text else 'already current'}")
        return 0
    bad = 0
    if new != text:
        sys.stderr.write(f"candoc: {doc} is stale against the DBC; run: python3 can/candoc.py update {doc}\n")
        bad = 1
    for name, joints in ROBOTS:
        ld = bus(db, joints)["load"]
        status = "ok" if ld <= LIMIT else "OVER"
        print(f"candoc: {name} bus load {ld * 100:.1f} % (limit {LIMIT * 100:.0f} %): {status}")
        bad |= ld > LIMIT
    if not bad:
        print(f"candoc: {doc} matches the DBC")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
