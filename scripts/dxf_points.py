#!/usr/bin/env python3
"""dxf_points.py FILE.dxf [--entity NAME] [--step M] [--list]

Convert the seam drawn in a DXF file into the points CSV of the `points`
seam kind (docs/seams.md §11): x,y,z in metres, world (WCS) coordinates of
the drawing, one row every --step metres at most (default 0.001) and at every
vertex; arcs, circles, ellipses and splines flattened to 1 µm sagitta.

Entities: LINE, ARC, CIRCLE, ELLIPSE, LWPOLYLINE (bulges), POLYLINE (2-D and
3-D), SPLINE, in model space, through ezdxf's path builder (OCS and
extrusions handled by ezdxf). --entity NAME picks by handle (e.g. 2F) or by
layer name; without it every supported entity is used. The pieces must
chain end to start (in any order and direction: they are ordered and
reversed as needed) into ONE path, else the message lists them.

Units: $INSUNITS of the drawing (unset: millimetres, said in a comment).
--list prints the entities (type, handle, layer, length) instead.
Exit 0; 2 on a bad file or selection (one line on stderr).
"""
import argparse
import math
import sys


def fail(msg):
    print(f"dxf: {msg}", file=sys.stderr)
    sys.exit(2)


KINDS = ("LINE", "ARC", "CIRCLE", "ELLIPSE", "LWPOLYLINE", "POLYLINE", "SPLINE")


def main(argv):
    ap = argparse.ArgumentParser(prog="dxf_points.py", add_help=True)
    ap.add_argument("file")
    ap.add_argument("--entity")
    ap.add_argument("--step", type=float, default=0.001)
    ap.add_argument("--list", action="store_true")
    a = ap.parse_args(argv[1:])
    if not (a.step > 0):
        fail("--step must be > 0")
    try:
        import ezdxf
        from ezdxf import path as ezpath
        from ezdxf import recover, units
    except ImportError:
        fail("ezdxf is not installed in this Python (run `make deps`)")
    try:
        doc, auditor = recover.readfile(a.file)
    except IOError as e:
        fail(f"{a.file}: cannot read: {e}")
    except ezdxf.DXFStructureError as e:
        fail(f"{a.file}: not a DXF file ({e})")
    if auditor.has_errors:
        fail(f"{a.file}: the DXF has {len(auditor.errors)} unrecoverable error(s)")
    code = doc.header.get("$INSUNITS", 0)
    assumed = code == 0
    if assumed:
        code = units.MM
    try:
        scale = units.conversion_factor(code, units.M)
    except Exception:
        fail(f"{a.file}: $INSUNITS = {code} is not a length unit")
    msp = doc.modelspace()
    cand = [e for e in msp if e.dxftype() in KINDS]
    if a.list:
        for e in cand:
            try:
                p = ezpath.make_path(e)
                pts = list(p.flattening(1e-6 / scale))
                L = sum(math.dist(pts[i], pts[i + 1]) for i in range(len(pts) - 1)) * scale
            except Exception:
                L = float("nan")
            print(f"{e.dxftype():10s} handle {e.dxf.handle:>6s} layer {e.dxf.layer:16s} length {L:.6g} m")
        return 0
    if a.entity:
        want = a.entity.upper()
        sel = [e for e in cand if e.dxf.handle.upper() == want] or [e for e in cand if e.dxf.layer == a.entity]
        if not sel:
            layers = sorted({e.dxf.layer for e in cand})
            fail(f"{a.file}: no supported entity with handle or layer '{a.entity}' "
                 f"(layers: {', '.join(layers) or 'none'}; see --list)")
    else:
        sel = cand
    if not sel:
        others = sorted({e.dxftype() for e in msp})
        fail(f"{a.file}: no LINE/ARC/CIRCLE/ELLIPSE/LWPOLYLINE/POLYLINE/SPLINE in model space "
             f"(found: {', '.join(others) or 'nothing'})")
    # each entity as a polyline in metres (vertices kept exactly)
    pieces = []
    for e in sel:
        try:
            p = ezpath.make_path(e)
        except Exception as ex:
            fail(f"{a.file}: {e.dxftype()} {e.dxf.handle}: cannot convert ({ex})")
        pts = [(v.x * scale, v.y * scale, v.z * scale) for v in p.flattening(1e-6 / scale, segments=4)]
        dedup = [pts[0]]
        for q in pts[1:]:
            if math.dist(q, dedup[-1]) > 1e-12:
                dedup.append(q)
        if len(dedup) < 2:
            continue
        pieces.append((f"{e.dxftype()} {e.dxf.handle} (layer {e.dxf.layer})", dedup))
    if not pieces:
        fail(f"{a.file}: the selected entities have no length")
    ext = max(max(abs(c) for q in pts for c in q) for _, pts in pieces)
    tol = max(1e-9, 1e-9 * ext, 1e-6 * scale)  # 1e-6 drawing units, at least a nanometre
    chain = chain_pieces(pieces, tol)
    if chain is None:
        names = "; ".join(n for n, _ in pieces[:8])
        fail(f"{a.file}: the {len(pieces)} selected entities do not join end to start into one path "
             f"({names}{' …' if len(pieces) > 8 else ''}): pick one path with --entity HANDLE|LAYER")
    out = [chain[0]]
    for q in chain[1:]:
        p0 = out[-1]
        d = math.dist(p0, q)
        if d <= tol:
            continue
        k = max(1, math.ceil(d / a.step - 1e-9))
        for j in range(1, k + 1):
            t = j / k
            out.append(tuple(p0[i] + (q[i] - p0[i]) * t for i in range(3)))
    print(f"# {a.file}: {len(pieces)} entit{'y' if len(pieces) == 1 else 'ies'}, units "
          f"{'mm (assumed: $INSUNITS unset)' if assumed else units.unit_name(code)}, step {a.step:g} m")
    print("x,y,z")
    w = sys.stdout.write
    for q in out:
        w(f"{q[0]:.9f},{q[1]:.9f},{q[2]:.9f}\n")
    return 0


def chain_pieces(pieces, tol):
    """Order and orient the pieces into one path; None if they do not chain."""
    rest = [list(p) for _, p in pieces]
    if len(rest) == 1:
        return rest[0]

    def ends_free(i):
        # how many other pieces touch each end of piece i
        a, b = rest[i][0], rest[i][-1]
        ca = sum(1 for j, q in enumerate(rest) if j != i and (math.dist(a, q[0]) <= tol or math.dist(a, q[-1]) <= tol))
        cb = sum(1 for j, q in enumerate(rest) if j != i and (math.dist(b, q[0]) <= tol or math.dist(b, q[-1]) <= tol))
        return ca, cb

    # start at a piece with a free end (an open chain), else anywhere (a loop)
    start, flip = 0, False
    for i in range(len(rest)):
        ca, cb = ends_free(i)
        if ca == 0:
            start, flip = i, False
            break
        if cb == 0:
            start, flip = i, True
            break
    cur = rest.pop(start)
    if flip:
        cur.reverse()
    path = cur[:]
    while rest:
        end = path[-1]
        hit = None
        for j, q in enumerate(rest):
            if math.dist(end, q[0]) <= tol:
                hit = (j, False)
                break
            if math.dist(end, q[-1]) <= tol:
                hit = (j, True)
                break
        if hit is None:
            return None
        q = rest.pop(hit[0])
        if hit[1]:
            q.reverse()
        path.extend(q[1:])
    return path


if __name__ == "__main__":
    sys.exit(main(sys.argv))
