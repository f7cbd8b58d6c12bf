"""jobmsg.py — the job message (proto/common/wt_jobmsg.h) written again, in
Python, from the header's description of the wire format only: the tests'
independent implementation (tests/lcm/sup_check.py sends its STARTs with it,
so the C decoder in the controller is checked against a second encoder).

    encode(seam, speed=0.01, accel=0.1, jerk=1.0, overlap=0.0, work=0.0,
           travel=0.0, bisect=False, place=None, weave=None,
           force=None, q_start=None) -> bytes
    (place None: no PLACE section, the controller places the seam)
    decode(b) -> dict of the sections (raises ValueError)
"""
import binascii
import struct

VERSION = 1
REQUIRED = 0x01
SEAM_SPEC, PLACE, TRAVEL, TORCH, WEAVE, FORCE, Q_START = 1, 2, 3, 4, 5, 6, 7
IDENTITY = (1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0)
# WEAVE: u8 shape; f32 amplitude, freq, length, height, bias, dwell_left, dwell_centre, dwell_right, round, ramp
WEAVE_NONE = (0,) + (0.0,) * 10
# FORCE: u8 force_mode; f32 N_pr, v_pr, lambda, gamma, N_max, qd_band, delay, band_ref; i8 dir;
#        u8 model_ee, coulomb_ref; f32 standoff, clearance
FORCE_FMT = "<B8fbBB2f"


def _section(sid, payload, flags=REQUIRED):
    return struct.pack("<BBH", sid, flags, len(payload)) + payload


def encode(seam, speed=0.01, accel=0.1, jerk=1.0, overlap=0.0, work=0.0, travel=0.0, bisect=False,
           place=None, weave=None, force=None, q_start=None, extra=b""):
    body = _section(SEAM_SPEC, seam.encode())
    if place is not None:
        body += _section(PLACE, struct.pack("<12d", *place))
    body += _section(TRAVEL, struct.pack("<4f", speed, accel, jerk, overlap))
    body += _section(TORCH, struct.pack("<2fB", work, travel, 1 if bisect else 0))
    body += _section(WEAVE, struct.pack("<B10f", *(weave or WEAVE_NONE)))
    if force:
        body += _section(FORCE, struct.pack(FORCE_FMT, *force))
    if q_start:
        body += _section(Q_START, struct.pack("<B6f", 1, *(list(q_start) + [0.0] * (6 - len(q_start)))), 0)
    body += extra
    total = 8 + len(body) + 4
    head = b"WJ" + struct.pack("<BBI", VERSION, 0, total)
    msg = head + body
    return msg + struct.pack("<I", binascii.crc32(msg) & 0xFFFFFFFF)


def decode(b):
    if len(b) < 12 or b[:2] != b"WJ":
        raise ValueError("not a job message")
    version, _, total = struct.unpack_from("<BBI", b, 2)
    if version != VERSION or total != len(b):
        raise ValueError("version or length")
    if binascii.crc32(b[:-4]) & 0xFFFFFFFF != struct.unpack_from("<I", b, len(b) - 4)[0]:
        raise ValueError("CRC mismatch")
    out, at = {}, 8
    while at < len(b) - 4:
        sid, flags, n = struct.unpack_from("<BBH", b, at)
        out[sid] = b[at + 4:at + 4 + n]
        at += 4 + n
    return out
