#!/usr/bin/env python3
"""The bus-load arithmetic of can/candoc.py, checked against bit-exact frames.

For every frame type of the DBC, real frames (seeded random payloads plus
all-0 / all-1 patterns) are laid out bit by bit as ISO 11898-1 says —
classic: SOF, 11-bit ID, RTR, IDE, r0, DLC, data, CRC-15; FD: SOF, ID, RRS,
IDE, FDF, res, BRS, ESI, DLC, data — and bit-stuffed (a complement after 5
equal bits). The test asserts that
  - the unstuffed classic frame is 47 + 8n bits,
  - no frame has more stuff bits than the worst-case formulas in candoc.py
    (classic floor((34 + 8n - 1)/4); FD at most 4 in the 17 arbitration-phase
    bits and floor((22 + 8n - 1)/4) in all),
  - the stuffing rule itself reaches its bound floor((N-1)/4) on the
    worst-case pattern (so the bound is tight, not just safe),
and that docs/can.md's generated blocks match the DBC (candoc check).
Seed: 20240613.
"""
import os
import random
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "can"))
import candoc  # noqa: E402

SEED = 20240613
fails = 0


def check(cond, what):
    global fails
    if not cond:
        print("FAIL:", what)
        fails += 1


def bits_of(value, n):
    return [(value >> (n - 1 - i)) & 1 for i in range(n)]


def crc15(bits):
    crc = 0
    for b in bits:
        nxt = b ^ ((crc >> 14) & 1)
        crc = (crc << 1) & 0x7FFF
        if nxt:
            crc ^= 0x4599
    return crc


def stuff_count(bits, upto=None):
    """Stuff bits inserted into `bits`; with upto, also how many fall within
    the first `upto` original bits."""
    count = early = 0
    prev, run = None, 0
    for i, b in enumerate(bits):
        if b == prev:
            run += 1
        else:
            prev, run = b, 1
        if run == 5:
            count += 1
            if upto is not None and i < upto:
                early += 1
            prev, run = 1 - b, 1  # the stuff bit starts the next run
    return count, early


def dlc_code(n):
    return n if n <= 8 else {12: 9, 16: 10, 20: 11, 24: 12, 32: 13, 48: 14, 64: 15}[n]


def classic_frame(can_id, data):
    head = [0] + bits_of(can_id, 11) + [0, 0, 0] + bits_of(len(data), 4)
    body = head + [b for x in data for b in bits_of(x, 8)]
    return body + bits_of(crc15(body), 15)


def fd_dynamic(can_id, data):
    """The dynamically stuffed part of an FD base frame: SOF .. data."""
    return ([0] + bits_of(can_id, 11) + [0, 0, 1, 0, 1] + [0] + bits_of(dlc_code(len(data)), 4)
            + [b for x in data for b in bits_of(x, 8)])


def main():
    db = candoc.load_db(os.path.join(ROOT, "can", "weldtrack.dbc"))
    rng = random.Random(SEED)
    worst_seen = {}
    for m in db.messages:
        n = m.length
        payloads = [bytes(n), bytes([0xFF] * n)] + [bytes(rng.randrange(256) for _ in range(n)) for _ in range(3000)]
        for p in payloads:
            if n <= 8:
                f = classic_frame(m.frame_id, p)
                check(len(f) + 13 == 47 + 8 * n, f"{m.name}: classic frame is {len(f) + 13} bits unstuffed")
                s, _ = stuff_count(f)
                bound = (34 + 8 * n - 1) // 4
                check(s <= bound, f"{m.name} {p.hex()}: {s} stuff bits > {bound}")
                check(len(f) + 13 + s <= candoc.classic_bits(n), f"{m.name}: longer than classic_bits")
                worst_seen[m.name] = max(worst_seen.get(m.name, 0), s)
            f = fd_dynamic(m.frame_id, p)
            check(len(f) == 22 + 8 * n, f"{m.name}: FD dynamic part is {len(f)} bits")
            s, early = stuff_count(f, upto=17)
            check(early <= (17 - 1) // 4, f"{m.name}: {early} stuff bits in the arbitration phase")
            check(s <= (22 + 8 * n - 1) // 4, f"{m.name}: {s} FD stuff bits > bound")
    # the bound is reached: 0 0 0 0 0 1 1 1 1 0 0 0 0 1 1 1 1 ... (runs of 4 after the first 5)
    for nbits in (17, 34 + 64, 22 + 128):
        pat, b = [0] * 5, 1
        while len(pat) < nbits:
            pat += [b] * 4
            b ^= 1
        pat = pat[:nbits]
        check(stuff_count(pat)[0] == (nbits - 1) // 4, f"worst-case pattern of {nbits} bits")
    # the formulas' headline numbers, derived independently here
    check(candoc.classic_bits(8) == 47 + 64 + 24 == 135, "classic 8-byte frame = 135 bits")
    nom, dat = candoc.fd_bits(8)
    check((nom, dat) == (17 + 4 + 13, 1 + 4 + 64 + (21 - 4) + 4 + 17 + 6), "FD 8-byte frame bits")
    nom, dat = candoc.fd_bits(64)
    check(dat == 1 + 4 + 512 + (133 - 4) + 4 + 21 + 7, "FD 64-byte frame bits")
    print("most stuff bits seen (classic, random + 0/1 patterns):",
          ", ".join(f"{k} {v}/{(34 + 8 * db.get_message_by_name(k).length - 1) // 4}" for k, v in worst_seen.items()))
    r = subprocess.run([sys.executable, os.path.join(ROOT, "can", "candoc.py"), "check",
                        os.path.join(ROOT, "docs", "can.md")])
    check(r.returncode == 0, "docs/can.md generated blocks match the DBC and loads <= 60 %")
    if fails:
        print(f"{fails} checks failed")
        return 1
    print("bus-load arithmetic: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
