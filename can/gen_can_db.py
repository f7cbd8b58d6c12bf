#!/usr/bin/env python3
"""gen_can_db.py DBC OUTDIR [--probe] — what cantools' C generator does not emit.

From can/weldtrack.dbc (loaded with cantools, the same parser as the codec
generator and `cantools decode`) write into OUTDIR:

  wt_can_db.h, wt_can_db.c   firmware-side metadata: per message its ID,
                             length, FD flag, cycle / minimum gap, joint-count
                             range, E2E config (data ID, max delta and K from
                             the DBC attributes WtE2EDataId, WtE2EMaxDelta and
                             WtE2ETripAfter), and a wt_cansig descriptor
                             (factor, offset, raw range) for every signal but
                             Crc/Alive.
  wt_can_probe_tab.c         (--probe) test glue: pack/unpack every message
                             from/to an array of raw values in DBC signal
                             order, for tests/can/codec_probe.c.

It refuses (exit 1, naming the message and signal) a DBC that breaks the
protocol's rules: E2E header (Crc 0|8, Alive 8|4), little-endian integer
signals within ±2^24, 11-bit IDs, CAN/CAN-FD lengths (E2E: at most 24
bytes), a send rate for every frame, JointState0..N-1 with one layout on
consecutive IDs, and the E2E data IDs (firmware/wt_e2e.h): every frame its
own WtE2EDataId, and no two frames of one length that the CRC could mistake
for each other under any sequence numbers (their data IDs' CRC contributions
must lie in different cosets of the 16 contributions of the unsent sequence
bits 4..7).

gen_can_db.py DBC --suggest-data-ids prints, for every frame, a data ID that
satisfies the rule given the frames before it (keeping those already valid):
the way to pick one for a new frame.
"""
import os
import re
import sys

import cantools
from cantools.database.can.c_source import camel_to_snake_case

DB_NAME = "wt_can"  # the --database-name given to cantools' generator
FD_LENGTHS = {12, 16, 20, 24, 32, 48, 64}
E2E_FD_LENGTHS = {12, 16, 20, 24}  # firmware/wt_e2e.h: WT_E2E_MAX_LEN 24
E2E_MAX_DELTA = 8                  # WT_E2E_MAX_DELTA
RAW_LIMIT = 1 << 24


def _crc_table():
    t = []
    for b in range(256):
        r = b
        for _ in range(8):
            r = ((r << 1) ^ 0x1D) & 0xFF if r & 0x80 else (r << 1) & 0xFF
        t.append(r)
    return t


CRC_T = _crc_table()


def crc_raw(data, reg=0):
    """CRC-8/SAE-J1850 register update (no init, no final XOR): linear from reg 0."""
    for x in data:
        reg = CRC_T[reg ^ x]
    return reg


def id_contribution(data_id, length):
    """What the data ID adds to the CRC of a length-byte frame (linear part)."""
    return crc_raw([data_id & 0xFF, data_id >> 8, 0] + [0] * (length - 1))


def seq_contributions(length):
    """What the 16 values of the unsent sequence bits 4..7 add (a 4-dim subspace)."""
    return {crc_raw([0, 0, h] + [0] * (length - 1)) for h in range(16)}


def coset(data_id, length):
    """The data ID's contribution modulo the sequence subspace (its smallest representative)."""
    a = id_contribution(data_id, length)
    return min(a ^ v for v in seq_contributions(length))


def data_id_problems(msgs, data_ids):
    """Pairs (a, b, why) that break the data-ID rule; data_ids[i] for msgs[i]."""
    out = []
    for i, a in enumerate(msgs):
        for j in range(i):
            b = msgs[j]
            if data_ids[i] == data_ids[j]:
                out.append((a, b, f"the same data ID 0x{data_ids[i]:04x}"))
            elif a.length == b.length and coset(data_ids[i], a.length) == coset(data_ids[j], b.length):
                out.append((a, b, f"data IDs 0x{data_ids[i]:04x} and 0x{data_ids[j]:04x} differ in the CRC by "
                                  "what a sequence-number difference adds: a frame of one would pass as the other"))
    return out


def fail(msg):
    sys.stderr.write(f"gen_can_db: {msg}\n")
    sys.exit(1)


def attr(db, msg, name):
    """A message attribute's value, falling back to the DBC's default."""
    a = msg.dbc.attributes.get(name) if msg.dbc else None
    if a is not None:
        return a.value
    d = db.dbc.attribute_definitions.get(name)
    if d is None:
        fail(f"attribute {name} is not defined in the DBC")
    return d.default_value


def raw_bounds(sig):
    """Representable raw range of the signal's bits."""
    if sig.is_signed:
        return -(1 << (sig.length - 1)), (1 << (sig.length - 1)) - 1
    return 0, (1 << sig.length) - 1


def raw_range(sig, where):
    """The DBC's [min|max] as raw, inside the representable range."""
    lo, hi = raw_bounds(sig)
    f, o = sig.scale, sig.offset
    if not f > 0:
        fail(f"{where}: factor must be > 0")
    rmin = lo if sig.minimum is None else max(lo, int(round((sig.minimum - o) / f)))
    rmax = hi if sig.maximum is None else min(hi, int(round((sig.maximum - o) / f)))
    if rmin > rmax:
        fail(f"{where}: empty range [{sig.minimum}|{sig.maximum}]")
    if rmin < -RAW_LIMIT or rmax > RAW_LIMIT:
        fail(f"{where}: raw range {rmin}..{rmax} exceeds ±2^24 (not exact in float)")
    return rmin, rmax


def c_float(x):
    s = repr(float(x))
    if "e" not in s and "." not in s:
        s += ".0"
    return s + "f"


def ctype(sig):
    n = next(b for b in (8, 16, 32, 64) if sig.length <= b)
    return ("int" if sig.is_signed else "uint") + f"{n}_t"


def check(db):
    for m in db.messages:
        w = m.name
        if m.is_extended_frame or m.frame_id > 0x7FF:
            fail(f"{w}: only 11-bit IDs are allowed")
        if not (2 <= m.length <= 8 or m.length in FD_LENGTHS):
            fail(f"{w}: length {m.length} is not a CAN/CAN FD length >= 2")
        if m.length > 8 and not m.is_fd:
            fail(f"{w}: {m.length} bytes need VFrameFormat StandardCAN_FD")
        sigs = {s.name: s for s in m.signals}
        for name, start, length in (("Crc", 0, 8), ("Alive", 8, 4)):
            s = sigs.get(name)
            if s is None or s.start != start or s.length != length or s.is_signed or s.byte_order != "little_endian":
                fail(f"{w}: E2E header needs unsigned little-endian {name} at {start}|{length}")
        for s in m.signals:
            where = f"{w}.{s.name}"
            if s.byte_order != "little_endian":
                fail(f"{where}: signals are little-endian (Intel)")
            if s.is_float:
                fail(f"{where}: float signals are not allowed")
            raw_range(s, where)
        cyc = m.cycle_time or 0
        gap = attr(db, m, "GenMsgDelayTime")
        if attr(db, m, "GenMsgSendType") == "Cyclic" and cyc <= 0:
            fail(f"{w}: a cyclic frame needs GenMsgCycleTime")
        if cyc <= 0 and gap <= 0:
            fail(f"{w}: an event frame needs GenMsgDelayTime (its minimum gap bounds the bus load)")
        if not 1 <= attr(db, m, "WtE2EMaxDelta") <= E2E_MAX_DELTA or attr(db, m, "WtE2ETripAfter") < 1:
            fail(f"{w}: WtE2EMaxDelta must be 1..{E2E_MAX_DELTA} and WtE2ETripAfter >= 1 (firmware/wt_e2e.h)")
        if m.length > 8 and m.length not in E2E_FD_LENGTHS:
            fail(f"{w}: an E2E-protected frame is at most 24 bytes (CRC-8 Hamming distance, firmware/wt_e2e.h)")
        if not 1 <= attr(db, m, "WtE2EDataId") <= 0xFFFF:
            fail(f"{w}: needs its own WtE2EDataId (1..65535; gen_can_db.py DBC --suggest-data-ids)")
    bad = data_id_problems(db.messages, [attr(db, m, "WtE2EDataId") for m in db.messages])
    if bad:
        a, b, why = bad[0]
        fail(f"{a.name} and {b.name}: {why} (gen_can_db.py DBC --suggest-data-ids)")
    joints = sorted((int(re.fullmatch(r"JointState(\d+)", m.name).group(1)), m)
                    for m in db.messages if re.fullmatch(r"JointState\d+", m.name))
    if not joints or [j for j, _ in joints] != list(range(len(joints))):
        fail("JointState0..N-1 must all exist")
    ref = joints[0][1]
    layout = lambda m: [(s.name, s.start, s.length, s.is_signed, s.scale, s.offset, s.minimum, s.maximum)
                        for s in m.signals]
    for j, m in joints:
        if m.frame_id != ref.frame_id + j:
            fail(f"{m.name}: joint frames must have consecutive IDs from {ref.frame_id:#x}")
        if layout(m) != layout(ref) or m.length != ref.length:
            fail(f"{m.name}: layout differs from {ref.name}")
    return [m for _, m in joints]


def suggest(db):
    """A valid data ID per frame: kept if it already fits the frames before it,
    else the first fit counting up from a hash of the name (not from the CAN ID)."""
    chosen = []
    for k, m in enumerate(db.messages):
        d = attr(db, m, "WtE2EDataId")
        if not (1 <= d <= 0xFFFF and not data_id_problems(db.messages[:k + 1], chosen + [d])):
            d = (crc_raw(m.name.encode()) << 8 | crc_raw(m.name.encode()[::-1])) or 1
            while d == 0 or data_id_problems(db.messages[:k + 1], chosen + [d]):
                d = (d + 1) & 0xFFFF
        chosen.append(d)
        print(f'BA_ "WtE2EDataId" BO_ {m.frame_id} {d};  # {m.name} 0x{d:04x}')
    return 0


def main(argv):
    args = [a for a in argv if not a.startswith("--")]
    flags = [a for a in argv if a.startswith("--")]
    if flags == ["--suggest-data-ids"] and len(args) == 1:
        return suggest(cantools.database.load_file(args[0], strict=True))
    if len(args) != 2 or any(a not in ("--probe",) for a in flags):
        sys.stderr.write(__doc__)
        return 2
    dbc, out = args
    db = cantools.database.load_file(dbc, strict=True)
    joints = check(db)
    msgs = db.messages
    os.makedirs(out, exist_ok=True)
    src = os.path.relpath(dbc)

    h = [f"/* Generated from {src} by can/gen_can_db.py — do not edit. */",
         "#ifndef WT_CAN_DB_H", "#define WT_CAN_DB_H", "",
         "#include <stdint.h>", '#include "wt_e2e.h"', '#include "wt_cansig.h"', '#include "wt_can.h"', "",
         "#ifdef __cplusplus", 'extern "C" {', "#endif", "",
         "/* One frame type of the protocol. */",
         "typedef struct {",
         "    const char *name;    /* DBC message name */",
         "    uint16_t id;         /* 11-bit CAN ID */",
         "    uint8_t length;      /* bytes */",
         "    uint8_t fd;          /* 1: needs CAN FD (longer than 8 bytes) */",
         "    uint16_t cycle_ms;   /* GenMsgCycleTime; 0: event frame */",
         "    uint16_t min_gap_ms; /* GenMsgDelayTime: least time between two frames, 0 none */",
         "    uint8_t min_joints;  /* on the bus of a robot with min_joints..max_joints joints */",
         "    uint8_t max_joints;",
         "    wt_e2e_cfg e2e;      /* data ID (WtE2EDataId), length, max delta, K */",
         "} wt_can_db_msg;", "",
         f"#define WT_CAN_DB_N_MSGS {len(msgs)}", "",
         "/* Indices into wt_can_db_msgs. */", "enum {"]
    for i, m in enumerate(msgs):
        h.append(f"    WT_CAN_DB_{camel_to_snake_case(m.name).upper()} = {i},")
    h += ["};", "",
          "extern const wt_can_db_msg wt_can_db_msgs[WT_CAN_DB_N_MSGS];", "",
          "/* The frame type of a CAN ID: WT_OK, or WT_E_ARG if the ID is not in the",
          " * database (or out is NULL). O(WT_CAN_DB_N_MSGS). */",
          "wt_status wt_can_db_find(uint32_t id, const wt_can_db_msg **out);", "",
          f"/* JointState0..{len(joints) - 1}: one layout (that of JointState0), consecutive IDs. */",
          f"#define WT_CAN_DB_N_JOINT_STATES {len(joints)}",
          f"#define WT_CAN_DB_JOINT_STATE_ID(j) (0x{joints[0].frame_id:03x}u + (uint32_t)(j))", "",
          "/* Signal descriptors: wt_cansig_<message>_<signal> (cantools' snake-case names). */"]
    c = [f"/* Generated from {src} by can/gen_can_db.py — do not edit. */",
         '#include "wt_can_db.h"', "", "const wt_can_db_msg wt_can_db_msgs[WT_CAN_DB_N_MSGS] = {"]
    for m in msgs:
        c.append(f'    {{ "{m.name}", 0x{m.frame_id:03x}u, {m.length}u, {int(m.is_fd)}u, '
                 f'{m.cycle_time or 0}u, {attr(db, m, "GenMsgDelayTime")}u, '
                 f'{attr(db, m, "WtMinJoints")}u, {attr(db, m, "WtMaxJoints")}u, '
                 f'{{ 0x{attr(db, m, "WtE2EDataId"):04x}u, {m.length}u, {attr(db, m, "WtE2EMaxDelta")}u, '
                 f'{attr(db, m, "WtE2ETripAfter")}u }} }},')
    c += ["};", "",
          "wt_status wt_can_db_find(uint32_t id, const wt_can_db_msg **out)",
          "{",
          "    if (!out) return WT_E_ARG;",
          "    for (int i = 0; i < WT_CAN_DB_N_MSGS; ++i)",
          "        if (wt_can_db_msgs[i].id == id) { *out = &wt_can_db_msgs[i]; return WT_OK; }",
          "    return WT_E_ARG;",
          "}", ""]
    for m in msgs:
        for s in m.signals:
            if s.name in ("Crc", "Alive"):
                continue
            name = f"wt_cansig_{camel_to_snake_case(m.name)}_{camel_to_snake_case(s.name)}"
            rmin, rmax = raw_range(s, f"{m.name}.{s.name}")
            unit = f' [{s.unit}]' if s.unit else ""
            h.append(f"extern const wt_cansig {name};{' /*' + unit + ' */' if unit else ''}")
            c.append(f"const wt_cansig {name} = {{ {c_float(s.scale)}, {c_float(s.offset)}, {rmin}, {rmax} }};")
    h += ["", "#ifdef __cplusplus", "}", "#endif", "#endif", ""]
    with open(os.path.join(out, "wt_can_db.h"), "w") as f:
        f.write("\n".join(h))
    with open(os.path.join(out, "wt_can_db.c"), "w") as f:
        f.write("\n".join(c) + "\n")

    if "--probe" in argv:
        p = [f"/* Generated from {src} by can/gen_can_db.py --probe — do not edit. */",
             '#include "codec_probe.h"', ""]
        for m in msgs:
            sn = camel_to_snake_case(m.name)
            p += [f"static int pack_{sn}(const int64_t *v, uint8_t *out, size_t size)", "{",
                  f"    struct {DB_NAME}_{sn}_t s;", f"    {DB_NAME}_{sn}_init(&s);"]
            p += [f"    s.{camel_to_snake_case(x.name)} = ({ctype(x)})v[{i}];" for i, x in enumerate(m.signals)]
            p += [f"    return {DB_NAME}_{sn}_pack(out, &s, size);", "}",
                  f"static int unpack_{sn}(const uint8_t *in, size_t size, int64_t *v)", "{",
                  f"    struct {DB_NAME}_{sn}_t s;",
                  f"    int r = {DB_NAME}_{sn}_unpack(&s, in, size);"]
            p += [f"    v[{i}] = (int64_t)s.{camel_to_snake_case(x.name)};" for i, x in enumerate(m.signals)]
            p += ["    return r;", "}"]
        p += ["", "const probe_msg probe_msgs[] = {"]
        for m in msgs:
            sn = camel_to_snake_case(m.name)
            sigs = ", ".join(f'"{x.name}"' for x in m.signals)
            lo = ", ".join(str(raw_bounds(x)[0]) for x in m.signals)
            hi = ", ".join(str(raw_bounds(x)[1]) for x in m.signals)
            desc = ", ".join("NULL" if x.name in ("Crc", "Alive")
                             else f"&wt_cansig_{sn}_{camel_to_snake_case(x.name)}" for x in m.signals)
            p.append(f'    {{ "{m.name}", WT_CAN_DB_{sn.upper()}, {len(m.signals)}, {{ {sigs} }}, '
                     f'{{ {lo} }}, {{ {hi} }}, {{ {desc} }}, pack_{sn}, unpack_{sn} }},')
        p += ["    { NULL, 0, 0, { NULL }, { 0 }, { 0 }, { NULL }, NULL, NULL },", "};", ""]
        with open(os.path.join(out, "wt_can_probe_tab.c"), "w") as f:
            f.write("\n".join(p))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
