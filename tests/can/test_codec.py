#!/usr/bin/env python3
"""test_codec.py PROBE — the firmware's CAN codec agrees with cantools.

PROBE is $(BUILD)/tests/can/codec_probe: the cantools-generated C pack/unpack,
wt_cansig scaling and wt_e2e protection behind a line protocol. cantools
(Python) is the reference implementation of the DBC. Checked, for every
message of can/weldtrack.dbc:

  C -> Python   frames the probe builds from raw values drawn with the seeded
                wt_rng (seed 20240613; the range ends first) decode in
                cantools to the same raw values and cantools re-encodes them
                to the same bytes; their CRC (byte 0) equals a CRC-8/SAE-J1850
                computed here, independently, over (data ID low, data ID high,
                sequence >> 4, bytes 1..), the data ID the DBC's WtE2EDataId
                and the sequence k·37 mod 256 of the k-th frame.
  Python -> C   frames cantools encodes from random raw values (Python's
                random, seed 20240613) unpack in C to the same values.
  scaling       random physical values, rounded to float32 (as C holds them)
                and kept 0.01 LSB away from rounding ties, encode in C to
                cantools' raw value;
                out-of-range values saturate in C where cantools refuses; raw
                values decode in C to cantools' physical value within float
                rounding (bound stated below).
  E2E           protect sets counter and CRC as documented; check learns the
                result fresh (INITIAL), accepts it after its predecessor (OK),
                refuses it 16 transmissions late, flags a wrong length and a
                flipped bit.
  decode CLI    `python -m cantools decode` reads candump-format lines of the
                probe's frames (the README's live-bus recipe, offline).
"""
import math
import os
import random
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DBC = os.path.join(ROOT, "can", "weldtrack.dbc")
SEED = 20240613
N_GEN = 150       # frames per message from C
N_PY = 150        # frames per message from Python
N_PHYS = 60       # physical values per scaled signal

import cantools  # noqa: E402

fails = 0
checks = 0


def check(cond, what):
    global fails, checks
    checks += 1
    if not cond:
        fails += 1
        if fails <= 20:
            print("FAIL:", what)


def f32(x):
    """x rounded to float32, as the C side will hold it."""
    return struct.unpack("f", struct.pack("f", x))[0]


def crc8_j1850(data):
    reg = 0xFF
    for x in data:
        reg ^= x
        for _ in range(8):
            reg = ((reg << 1) ^ 0x1D) & 0xFF if reg & 0x80 else (reg << 1) & 0xFF
    return reg ^ 0xFF


def data_id(m):
    return m.dbc.attributes["WtE2EDataId"].value


def frame_crc(m, seq, data):
    d = data_id(m)
    return crc8_j1850(bytes([d & 0xFF, d >> 8, seq >> 4]) + bytes(data[1:]))


def raw_limits(s):
    if s.is_signed:
        return -(1 << (s.length - 1)), (1 << (s.length - 1)) - 1
    return 0, (1 << s.length) - 1


def dbc_raw_range(s):
    lo, hi = raw_limits(s)
    rmin = max(lo, round((s.minimum - s.offset) / s.scale)) if s.minimum is not None else lo
    rmax = min(hi, round((s.maximum - s.offset) / s.scale)) if s.maximum is not None else hi
    return rmin, rmax


def run_probe(probe, lines):
    r = subprocess.run([probe], input="\n".join(lines) + "\n", capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        print("probe failed:", r.stderr)
        sys.exit(1)
    return r.stdout.splitlines()


def main(argv):
    if len(argv) != 1:
        print(__doc__)
        return 2
    probe = argv[0]
    db = cantools.database.load_file(DBC, strict=True)
    rng = random.Random(SEED)

    # ---- C -> Python
    out = run_probe(probe, [f"gen {SEED} {N_GEN}"])
    check(out and out[-1] == "end", "gen ends with 'end'")
    seen = {}
    for line in out[:-1]:
        parts = line.split()
        check(parts[0] != "ERR", f"probe: {line}")
        if parts[0] == "ERR":
            continue
        m = db.get_message_by_name(parts[0])
        data = bytes.fromhex(parts[1])
        vals = [int(x) for x in parts[2:]]
        seen[m.name] = seen.get(m.name, 0) + 1
        check(len(data) == m.length, f"{m.name}: length {len(data)}")
        dec = m.decode(data, decode_choices=False, scaling=False)
        want = {s.name: v for s, v in zip(m.signals, vals)}
        check(dec == want, f"{m.name} {parts[1]}: cantools decodes {dec}, C packed {want}")
        enc = m.encode(want, scaling=False, strict=False)
        check(enc == data, f"{m.name}: cantools encodes {enc.hex()}, C {data.hex()}")
        seq = (seen[m.name] - 1) * 37 % 256
        check(data[1] & 0x0F == seq & 0x0F and data[0] == frame_crc(m, seq, data), f"{m.name} {parts[1]}: CRC byte")
    for m in db.messages:
        check(seen.get(m.name) == N_GEN, f"{m.name}: {seen.get(m.name)} frames from C, want {N_GEN}")

    # ---- Python -> C
    cmds, expect = [], []
    for m in db.messages:
        for k in range(N_PY):
            vals = {}
            for s in m.signals:
                lo, hi = raw_limits(s)
                vals[s.name] = lo if k == 0 else hi if k == 1 else rng.randint(lo, hi)
            data = m.encode(vals, scaling=False, strict=False)
            cmds.append(f"unpack {m.name} {data.hex()}")
            expect.append((m, data, [vals[s.name] for s in m.signals]))
            cmds.append(f"pack {m.name} " + " ".join(str(vals[s.name]) for s in m.signals))
            expect.append((m, data, None))
    for line, (m, data, vals) in zip(run_probe(probe, cmds), expect):
        if vals is not None:
            check([int(x) for x in line.split()] == vals, f"{m.name} {data.hex()}: C unpacks {line}, want {vals}")
        else:
            check(line == data.hex().upper(), f"{m.name}: C packs {line}, cantools {data.hex()}")

    # ---- scaling
    cmds, expect = [], []
    for m in db.messages:
        for s in m.signals:
            if s.name in ("Crc", "Alive"):
                continue
            rmin, rmax = dbc_raw_range(s)
            base = {x.name: (x.minimum if x.minimum is not None and x.minimum > 0 else 0) for x in m.signals}
            for k in range(N_PHYS):
                r = rmin if k == 0 else rmax if k == 1 else rng.randint(rmin, rmax)
                frac = 0.0 if k < 2 else rng.uniform(-0.45, 0.45)
                if r == rmin and frac < 0:
                    frac = -frac
                if r == rmax and frac > 0:
                    frac = -frac
                phys = f32((r + frac) * s.scale + s.offset)
                q = (phys - s.offset) / s.scale
                if abs(abs(q - math.trunc(q)) - 0.5) < 0.01:  # float32 moved it onto a tie
                    phys = f32(r * s.scale + s.offset)
                vals = dict(base, **{s.name: phys})
                # strict=False: float32 may put an end value a hair outside [min|max]
                ref = m.decode(m.encode(vals, scaling=True, strict=False), scaling=False, decode_choices=False)[s.name]
                cmds.append(f"encode {m.name} {s.name} {phys!r}")
                expect.append(("enc", m, s, phys, ref))
                cmds.append(f"decode {m.name} {s.name} {r}")
                expect.append(("dec", m, s, r, r * s.scale + s.offset))
            # out of range: C saturates, cantools refuses
            for phys, end in (((rmax + 10) * s.scale + s.offset, rmax), ((rmin - 10) * s.scale + s.offset, rmin)):
                try:
                    m.encode(dict(base, **{s.name: phys}), scaling=True, strict=True)
                    refused = False
                except Exception:
                    refused = True
                check(refused, f"{m.name}.{s.name}: cantools accepted out-of-range {phys}")
                cmds.append(f"encode {m.name} {s.name} {phys!r}")
                expect.append(("sat", m, s, phys, end))
    for line, (kind, m, s, x, ref) in zip(run_probe(probe, cmds), expect):
        a, st = line.split()
        w = f"{m.name}.{s.name} {kind} {x!r}"
        if kind == "enc":
            check(int(a) == ref and st == "ok", f"{w}: C {line}, cantools raw {ref}")
        elif kind == "sat":
            check(int(a) == ref and st == "out-of-range", f"{w}: C {line}, want {ref} out-of-range")
        else:
            # float: (float)raw exact (|raw| <= 2^24), factor rounded to float
            # (2^-24 relative), the product and the sum rounded once each:
            # |C - exact| <= 3 * 2^-24 * (|raw * factor| + |offset|).
            tol = 3 * 2.0 ** -24 * (abs(x * s.scale) + abs(s.offset)) + 1e-30
            check(abs(float(a) - ref) <= tol and st == "ok", f"{w}: C {line}, cantools {ref!r} (tol {tol:.3g})")

    # ---- E2E
    cmds, expect = [], []
    for m in db.messages:
        for k in range(20):
            vals = {sg.name: rng.randint(*raw_limits(sg)) for sg in m.signals}
            data = bytearray(m.encode(vals, scaling=False, strict=False))
            ctr = k * 13 % 256
            cmds.append(f"protect {m.name} {ctr} {data.hex()}")
            want = bytearray(data)
            want[1] = (want[1] & 0xF0) | (ctr & 0x0F)
            want[0] = frame_crc(m, ctr, want)
            expect.append(("protect", m, bytes(want)))
            cmds.append(f"check {m.name} {bytes(want).hex()}")
            expect.append(("check", m, "initial"))
            cmds.append(f"check {m.name} {bytes(want).hex()} {(ctr - 1) % 256}")
            expect.append(("check", m, "ok"))
            cmds.append(f"check {m.name} {bytes(want).hex()} {(ctr + 15) % 256}")
            expect.append(("check", m, "wrong-crc"))  # 16 older than expected: bits 4..7 differ
        cmds.append(f"check {m.name} {bytes(want[:-1]).hex()}")
        expect.append(("check", m, "wrong-length"))
        bad = bytearray(want)
        bad[-1] ^= 0x01
        cmds.append(f"check {m.name} {bytes(bad).hex()} {(ctr - 1) % 256}")
        expect.append(("check", m, "wrong-crc"))
    for line, (kind, m, want) in zip(run_probe(probe, cmds), expect):
        if kind == "protect":
            check(line == want.hex().upper(), f"{m.name}: protect gives {line}, want {want.hex()}")
        else:
            check(line == want, f"{m.name}: check says {line}, want {want}")

    # ---- cantools decode on candump-format text (classic and FD lines)
    dump = []
    for line in out[:-1]:
        name, hexdata = line.split()[:2]
        m = db.get_message_by_name(name)
        b = bytes.fromhex(hexdata)
        dump.append(f"  vcan0  {m.frame_id:03X}   [{len(b)}]  " + " ".join(f"{x:02X}" for x in b))
    r = subprocess.run([sys.executable, "-m", "cantools", "decode", "--single-line", DBC],
                       input="\n".join(dump) + "\n", capture_output=True, text=True, timeout=120)
    decoded = [x for x in r.stdout.splitlines() if "::" in x]
    check(r.returncode == 0 and len(decoded) == len(dump),
          f"cantools decode: {len(decoded)} of {len(dump)} lines decoded (rc {r.returncode})")
    check(any("VoltageCmd6(" in x for x in decoded) and any("JointState5(" in x for x in decoded),
          "cantools decode names the frames")

    print(f"codec agreement: {checks - fails} of {checks} checks passed "
          f"({len(db.messages)} messages, seed {SEED})")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
