#!/usr/bin/env python3
"""plot_run.py RUN.csv OUTDIR [--x s|time] — the plots and the report of
`weldtrack run --out DIR` (docs/run.md, "Plots and report").

Reads the per-cycle CSV (columns by name) and, when present, the sidecar
run.json beside it (robot and joint names, seam kind and workpiece surfaces,
the programmed torch every 5 mm, the run's summary), and writes with
matplotlib (Agg, no display needed):
  path3d.png    the weld in 3-D with equal axes: the workpiece (pipes, plates,
                the surfaces of an intersection), the seam, the actual TCP (arc
                on highlighted), the torch axis every 10 mm; 2-D (x–y) for a
                planar robot (task of 2 rows)
  error.png     the weld window only: position (and orientation) error and the
                travel speed against its setpoint, against the arc length along
                the seam in mm (default) or the time (--x time); arc on shaded
  joints.png    joint positions in the weld window, by the robot file's names
  voltages.png  joint voltages (robot-file names) with the supply limits
  force.png     normal force vs setpoint (force mode only)
  report.html   one self-contained page: the summary's numbers, robot, seam,
                torch, and the plots embedded
  plots.json    each figure's axes (labels, limits): what the tests check
Exit 0 on success, 2 on a bad or empty CSV (the message names the problem).
"""
import base64
import csv
import html
import json
import math
import os
import sys


def fail(msg):
    print(f"plot_run: {msg}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if not rows:
        fail(f"{path}: no data rows")
    need = ["t", "s", "xd", "yd", "zd", "x", "y", "z", "err_pos_m", "speed_m_s", "speed_set_m_s", "weld", "arc"]
    missing = [c for c in need if c not in rows[0]]
    if missing:
        fail(f"{path}: missing columns {', '.join(missing)}")
    return rows


def load_info(outdir, csv_path):
    for d in (outdir, os.path.dirname(os.path.abspath(csv_path))):
        p = os.path.join(d, "run.json")
        if os.path.exists(p):
            try:
                with open(p) as f:
                    return json.load(f)
            except (OSError, ValueError) as e:
                fail(f"{p}: {e}")
    return {}


# ------------------------------------------------------------------ geometry

def mat_vec(M, v):
    return [sum(M[4 * r + c] * v[c] for c in range(3)) + M[4 * r + 3] for r in range(3)]


def rot_vec(M, v):
    return [sum(M[4 * r + c] * v[c] for c in range(3)) for r in range(3)]


def inv_point(M, p):
    d = [p[r] - M[4 * r + 3] for r in range(3)]
    return [sum(M[4 * r + c] * d[r] for r in range(3)) for c in range(3)]


def unit(v):
    n = math.sqrt(sum(x * x for x in v)) or 1.0
    return [x / n for x in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def perp_basis(a):
    a = unit(a)
    ref = [1, 0, 0] if abs(a[0]) < 0.9 else [0, 1, 0]
    e1 = unit(cross(a, ref))
    return e1, cross(a, e1)


def draw_workpiece(ax, info, seam_wp, np):
    """Surfaces around the seam (workpiece frame → world by the placement)."""
    seam = info.get("seam", {})
    M = seam.get("place") or [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
    if not seam_wp:
        return
    ext = max(max(p[i] for p in seam_wp) - min(p[i] for p in seam_wp) for i in range(3))
    margin = max(0.2 * ext, 0.01)
    style = dict(color="0.6", alpha=0.18, linewidth=0, shade=True)
    for s in seam.get("surfaces", []):
        k = s.get("kind")
        p, d = s.get("p", [0, 0, 0]), unit(s.get("dir", [0, 0, 1]))
        if k == "cylinder" and s.get("R", 0) > 0:
            R = s["R"]
            h = [dot([q[i] - p[i] for i in range(3)], d) for q in seam_wp]
            lo, hi = min(h) - margin, max(h) + margin
            e1, e2 = perp_basis(d)
            th = np.linspace(0, 2 * math.pi, 48)
            hh = np.linspace(lo, hi, 12)
            T, H = np.meshgrid(th, hh)
            pts = [[p[i] + H * d[i] + R * (np.cos(T) * e1[i] + np.sin(T) * e2[i]) for i in range(3)]]
            X, Y, Z = pts[0]
            W = [M[4 * r + 0] * X + M[4 * r + 1] * Y + M[4 * r + 2] * Z + M[4 * r + 3] for r in range(3)]
            ax.plot_surface(W[0], W[1], W[2], **style)
        elif k == "plane":
            e1, e2 = perp_basis(d)
            u = [dot([q[i] - p[i] for i in range(3)], e1) for q in seam_wp]
            v = [dot([q[i] - p[i] for i in range(3)], e2) for q in seam_wp]
            U, V = np.meshgrid(np.linspace(min(u) - margin, max(u) + margin, 2),
                               np.linspace(min(v) - margin, max(v) + margin, 2))
            X, Y, Z = [p[i] + U * e1[i] + V * e2[i] for i in range(3)]
            W = [M[4 * r + 0] * X + M[4 * r + 1] * Y + M[4 * r + 2] * Z + M[4 * r + 3] for r in range(3)]
            ax.plot_surface(W[0], W[1], W[2], **style)
        elif k == "sphere" and s.get("R", 0) > 0:
            R = s["R"]
            A, B = np.meshgrid(np.linspace(0, 2 * math.pi, 36), np.linspace(0, math.pi, 18))
            X, Y, Z = p[0] + R * np.cos(A) * np.sin(B), p[1] + R * np.sin(A) * np.sin(B), p[2] + R * np.cos(B)
            W = [M[4 * r + 0] * X + M[4 * r + 1] * Y + M[4 * r + 2] * Z + M[4 * r + 3] for r in range(3)]
            ax.plot_surface(W[0], W[1], W[2], **style)
        elif k in ("ellipse", "superellipse"):
            a, b = s.get("semi", [0.05, 0.05])
            n = s.get("exp", 2) if k == "superellipse" else 2
            ph = s.get("rot", 0.0)
            t = np.linspace(0, 2 * math.pi, 200)
            c, sn = np.cos(t), np.sin(t)
            X0 = a * np.sign(c) * np.abs(c) ** (2 / n)
            Y0 = b * np.sign(sn) * np.abs(sn) ** (2 / n)
            X = p[0] + X0 * math.cos(ph) - Y0 * math.sin(ph)
            Y = p[1] + X0 * math.sin(ph) + Y0 * math.cos(ph)
            for zz in (0.0, margin):
                W = [M[4 * r + 0] * X + M[4 * r + 1] * Y + M[4 * r + 2] * zz + M[4 * r + 3] for r in range(3)]
                ax.plot(W[0], W[1], W[2], color="0.45", lw=1)


def set_equal(ax, pts):
    import numpy as np
    P = np.array(pts)
    lo, hi = P.min(axis=0), P.max(axis=0)
    c, r = (lo + hi) / 2, max((hi - lo).max() / 2, 1e-3) * 1.1
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1))


# ------------------------------------------------------------------ plots

def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    xmode = "s"
    for i, a in enumerate(argv[1:]):
        if a.startswith("--x"):
            v = a.split("=", 1)[1] if "=" in a else (argv[i + 2] if i + 2 < len(argv) else "")
            if v in args:
                args.remove(v)
            if v not in ("s", "time"):
                fail(f"--x {v!r}: expected s (arc length, mm) or time")
            xmode = v
    if len(args) != 2:
        fail("usage: plot_run.py RUN.csv OUTDIR [--x s|time]")
    path, outdir = args
    rows = load(path)
    info = load_info(outdir, path)
    meta = info.get("info", {})
    summary = info.get("summary", {})

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    def col(name):
        return np.array([float(r[name]) for r in rows])

    t, s = col("t"), col("s")
    weld, arc = col("weld") > 0, col("arc") > 0
    xd, yd, zd, x, y, z = col("xd"), col("yd"), col("zd"), col("x"), col("y"), col("z")
    robot = meta.get("robot", {})
    joints = robot.get("joints", [])
    task_dim = robot.get("task_dim", 6 if len(joints) >= 6 else 3)
    written = []
    meta_out = {}  # plots.json: each figure's axes (limits, labels) — what the tests read

    def record(name, axs_list, **extra):
        d = {"axes": [{"xlabel": a.get_xlabel(), "ylabel": a.get_ylabel(), "xlim": list(a.get_xlim()),
                       "ylim": list(a.get_ylim())} for a in axs_list]}
        d.update(extra)
        meta_out[name] = d

    # ---------------------------------------------------------- the path
    axes = meta.get("seam", {}).get("torch_axes", [])
    seam_world = [a[1:4] for a in axes]
    M = meta.get("seam", {}).get("place")
    seam_wp = [inv_point(M, p) for p in seam_world] if M else seam_world
    if task_dim == 2:
        fig, ax = plt.subplots(figsize=(7, 6))
        ax.plot(xd[arc], yd[arc], "k--", lw=1, label="seam (arc on)")
        ax.plot(x, y, color="0.6", lw=0.8, label="actual, whole run")
        ax.plot(np.where(arc, x, np.nan), np.where(arc, y, np.nan), "r-", lw=1.5, label="actual, arc on")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]")
        ax.grid(True)
        ax.legend(loc="best", fontsize=8)
        ax.set_title(f"TCP path (planar robot {robot.get('name', '')})")
        record("path3d.png", [ax], projection="2d")
    else:
        fig = plt.figure(figsize=(7.5, 7))
        ax = fig.add_subplot(111, projection="3d")
        draw_workpiece(ax, meta, seam_wp, np)
        ax.plot(np.where(arc, xd, np.nan), np.where(arc, yd, np.nan), np.where(arc, zd, np.nan), "k--", lw=1,
                label="seam (arc on)")
        wx = weld | arc
        ax.plot(np.where(wx, x, np.nan), np.where(wx, y, np.nan), np.where(wx, z, np.nan), color="0.5", lw=0.6)
        ax.plot(np.where(arc, x, np.nan), np.where(arc, y, np.nan), np.where(arc, z, np.nan), "r-", lw=1.5,
                label="actual TCP, arc on")
        # the torch body every 10 mm: from the TCP back along −z (tool z points into the work)
        if axes:
            L = axes[-1][0] if axes else 0
            Lt = 0.02 if L <= 0 else min(0.03, max(0.008, 0.12 * L))
            last = -1e9
            for a in axes:
                if a[0] - last < 0.01 - 1e-9 and a is not axes[-1]:
                    continue
                last = a[0]
                p, zt = a[1:4], a[4:7]
                ax.plot([p[0], p[0] - Lt * zt[0]], [p[1], p[1] - Lt * zt[1]], [p[2], p[2] - Lt * zt[2]], "b-", lw=0.8)
            ax.plot([], [], "b-", lw=0.8, label="torch axis (every 10 mm)")
        pts = list(zip(xd[wx], yd[wx], zd[wx])) + list(zip(x[wx], y[wx], z[wx])) + seam_world
        if pts:
            set_equal(ax, pts)
        ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]"); ax.set_zlabel("z [m]")
        ax.legend(loc="upper left", fontsize=8)
        kind = meta.get("seam", {}).get("kind")
        ax.set_title("Weld" + (f": {kind} seam" if kind else "") + (f", {robot['name']}" if robot.get("name") else ""))
        lims = [ax.get_xlim(), ax.get_ylim(), ax.get_zlim()]
        record("path3d.png", [], projection="3d", ranges=[l[1] - l[0] for l in lims],
               surfaces=len(meta.get("seam", {}).get("surfaces", [])), torch_axes=len(axes))
    fig.tight_layout()
    fig.savefig(f"{outdir}/path3d.png", dpi=110)
    plt.close(fig)
    written.append(("path3d.png", "The weld: workpiece, seam, actual TCP and torch axis"))

    # ---------------------------------------------------------- tracking, weld window only
    win = weld if weld.any() else arc
    if xmode == "s":
        X = 1e3 * s
        xlabel = "arc length along the seam [mm]"
    else:
        X = t
        xlabel = "t [s]"
    nan = np.nan
    has_ori = "err_ori_rad" in rows[0] and np.any(col("err_ori_rad")[win] != 0)
    npan = 3 if has_ori else 2
    fig, axs = plt.subplots(npan, 1, figsize=(8, 2.4 * npan + 0.6), sharex=True)

    def shade(a):
        if not arc.any():
            return
        edges = np.flatnonzero(np.diff(np.concatenate(([0], arc[win].astype(int), [0]))))
        xw = X[win]
        for i in range(0, len(edges) - 1, 2):
            lo, hi = xw[edges[i]], xw[min(edges[i + 1], len(xw)) - 1]
            a.axvspan(lo, hi, color="orange", alpha=0.12, lw=0)

    axs[0].plot(X[win], 1e3 * col("err_pos_m")[win], "b-", lw=0.8)
    axs[0].set_ylabel("position error [mm]")
    k = 1
    if has_ori:
        axs[1].plot(X[win], 1e3 * col("err_ori_rad")[win], "g-", lw=0.8)
        axs[1].set_ylabel("orientation error [mrad]")
        k = 2
    sp, ss = 1e3 * col("speed_m_s"), 1e3 * col("speed_set_m_s")
    axs[k].plot(X[win], sp[win], "b-", lw=0.8, label="travel speed")
    axs[k].plot(X[win], ss[win], "k--", lw=1, label="setpoint")
    if win.any():
        lo, hi = min(sp[win].min(), ss[win].min()), max(sp[win].max(), ss[win].max())
        pad = max(0.1 * (hi - lo), 0.05 * max(abs(hi), 1e-3))
        axs[k].set_ylim(lo - pad, hi + pad)
    axs[k].set_ylabel("speed [mm/s]")
    axs[k].legend(fontsize=8)
    for a in axs:
        a.grid(True)
        shade(a)
    axs[-1].set_xlabel(xlabel)
    fig.suptitle("Tracking in the weld window (arc on shaded)")
    record("error.png", list(axs), x=xmode)
    fig.tight_layout()
    fig.savefig(f"{outdir}/error.png", dpi=110)
    plt.close(fig)
    written.append(("error.png", "Tracking errors and travel speed in the weld window"))

    # ---------------------------------------------------------- joints
    qcols = [c for c in rows[0] if c.startswith("q") and c[1:].isdigit()]
    names = [j.get("name", f"q{i + 1}") for i, j in enumerate(joints)] or [f"joint {int(c[1:]) + 1}" for c in qcols]
    types = [j.get("type", "revolute") for j in joints] or ["revolute"] * len(qcols)
    fig, axq = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for i, c in enumerate(qcols):
        v = col(c)
        prism = i < len(types) and types[i] == "prismatic"
        (axq[1] if prism else axq[0]).plot(X[win], (1e3 * v if prism else np.degrees(v))[win], lw=0.9,
                                           label=names[i] if i < len(names) else c)
    axq[0].set_ylabel("revolute [deg]")
    axq[1].set_ylabel("prismatic [mm]")
    for a in axq:
        a.grid(True)
        if a.lines:
            a.legend(fontsize=8, ncol=3)
        shade(a)
    axq[1].set_xlabel(xlabel)
    fig.suptitle("Joint positions in the weld window")
    record("joints.png", list(axq), legend=[t.get_text() for a in axq if a.get_legend() for t in a.get_legend().get_texts()])
    fig.tight_layout()
    fig.savefig(f"{outdir}/joints.png", dpi=110)
    plt.close(fig)
    written.append(("joints.png", "Joint positions (robot-file names)"))

    ucols = [c for c in rows[0] if c.startswith("u") and c[1:].isdigit()]
    fig, ax = plt.subplots(figsize=(8, 4))
    for c in ucols:
        i = int(c[1:])
        ax.plot(t, col(c), lw=0.8, label=names[i] if i < len(names) else f"joint {i + 1}")
    if "supply_V" in rows[0]:
        sv = float(rows[0]["supply_V"])
        ax.axhline(sv, color="r", ls=":", lw=1)
        ax.axhline(-sv, color="r", ls=":", lw=1, label="supply")
    ax.set_xlabel("t [s] (whole run)"); ax.set_ylabel("voltage [V]")
    ax.legend(ncol=4, fontsize=8)
    ax.grid(True)
    ax.set_title("Joint voltages")
    fig.tight_layout()
    fig.savefig(f"{outdir}/voltages.png", dpi=110)
    plt.close(fig)
    written.append(("voltages.png", "Joint voltages against the supply"))

    if "force_set_N" in rows[0] and any(float(r["force_set_N"]) > 0 for r in rows):
        fig, ax = plt.subplots(figsize=(8, 3.5))
        ax.plot(X[win], col("force_N")[win], "b-", lw=0.8, label="measured")
        ax.plot(X[win], col("force_set_N")[win], "k--", lw=1, label="setpoint")
        ax.set_xlabel(xlabel); ax.set_ylabel("normal force [N]")
        ax.legend(); ax.grid(True)
        fig.tight_layout()
        fig.savefig(f"{outdir}/force.png", dpi=110)
        plt.close(fig)
        written.append(("force.png", "Normal force"))

    with open(f"{outdir}/plots.json", "w") as f:
        json.dump(meta_out, f, indent=1)
    write_report(outdir, meta, summary, written)
    return 0


# ------------------------------------------------------------------ report

def fmt(v, scale=1.0, digits=4, unit=""):
    if v is None:
        return "not measured"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        if isinstance(v, float) and not math.isfinite(v):
            return "not measured"
        return f"{v * scale:.{digits}g}{(' ' + unit) if unit else ''}"
    return html.escape(str(v))


def write_report(outdir, meta, s, written):
    e = html.escape
    robot, seam, torch = meta.get("robot", {}), meta.get("seam", {}), meta.get("torch", {})
    status = s.get("status", "unknown")
    ok = status == "completed"
    rows = [
        ("Status", e(status) + (f" — {e(s.get('reason', ''))}" if s.get("reason") else "")),
        ("Seam length", fmt(s.get("length_m"), 1e3, 5, "mm")),
        ("Weld time", fmt(s.get("weld_time_s"), 1, 5, "s")),
        ("Position error rms / max", f"{fmt(s.get('pos_err_rms_m'), 1e3, 3, 'mm')} / {fmt(s.get('pos_err_max_m'), 1e3, 3, 'mm')}"),
    ]
    if "ori_err_rms_rad" in s:
        rows.append(("Orientation error rms / max",
                     f"{fmt(s.get('ori_err_rms_rad'), 1e3, 3, 'mrad')} / {fmt(s.get('ori_err_max_rad'), 1e3, 3, 'mrad')}"))
    if s.get("axis_err_rms_rad") is not None:  # issue 18: the torch axis and the spin about it
        rows.append(("Torch-axis error rms / max",
                     f"{fmt(s.get('axis_err_rms_rad'), 1e3, 3, 'mrad')} / {fmt(s.get('axis_err_max_rad'), 1e3, 3, 'mrad')}"))
        rows.append(("Spin about the torch axis", f"{fmt(s.get('spin_min_deg'), 1, 4, '°')} … {fmt(s.get('spin_max_deg'), 1, 4, '°')}"))
        rows.append(("Min joint-limit margin / manipulability",
                     f"{fmt(s.get('min_limit_margin_rad'), 1, 3, 'rad')} / {fmt(s.get('min_manipulability'), 1, 3)}"))
    rows += [
        ("Travel speed error (cruise)", fmt(s.get("speed_err_rel"), 100, 3, "%")),
        ("Voltage saturation", fmt(s.get("sat_time_s"), 1, 3, "s")),
        ("IK iterations mean / max", f"{fmt(s.get('ik_iter_mean'), 1, 3)} / {fmt(s.get('ik_iter_max'))}"),
        ("Cycle time p50 / p99 / max", f"{fmt(s.get('cycle_us_p50'), 1, 3, 'µs')} / {fmt(s.get('cycle_us_p99'), 1, 3, 'µs')} / {fmt(s.get('cycle_us_max'), 1, 3, 'µs')}"),
        ("Deadline misses", fmt(s.get("deadline_misses"))),
        ("Faults", e(", ".join(s.get("faults", []))) or "none"),
        ("Simulated / wall time", f"{fmt(s.get('sim_time_s'), 1, 4, 's')} / {fmt(s.get('wall_time_s'), 1, 3, 's')}"),
        ("Transport", fmt(s.get("transport"))),
    ]
    jn = ", ".join(f"{e(j.get('name', ''))} ({j.get('type', '')[0:1]})" for j in robot.get("joints", []))
    setup = [
        ("Robot", f"{e(robot.get('name', s.get('robot', '')))} — {jn}"),
        ("Seam", f"{e(seam.get('kind', ''))}: {e(seam.get('spec') or seam.get('file') or '')}"),
        ("Torch", f"work {fmt(torch.get('work_deg'), 1, 4, '°')}{' from the bisector' if torch.get('bisect') else ''}, travel {fmt(torch.get('travel_deg'), 1, 4, '°')}"),
        ("Weave", e(meta.get("weave") or "none")),
        ("Travel speed", fmt(meta.get("speed_m_s"), 1e3, 4, "mm/s")),
        ("Control rate", fmt(meta.get("rate_hz"), 1, 5, "Hz")),
    ]
    if seam.get("fit"):
        setup.append(("Points fit", e(seam["fit"])))
    tr = lambda rs: "\n".join(f"<tr><th>{k}</th><td>{v}</td></tr>" for k, v in rs)
    figs = []
    for name, cap in written:
        with open(os.path.join(outdir, name), "rb") as f:
            b64 = base64.b64encode(f.read()).decode("ascii")
        figs.append(f'<figure><img alt="{e(cap)}" src="data:image/png;base64,{b64}"><figcaption>{e(cap)}</figcaption></figure>')
    doc = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>weldtrack run — {e(robot.get('name', ''))} — {e(status)}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; color: #222; max-width: 1100px; }}
h1 {{ font-size: 1.4em; }} .ok {{ color: #176117; }} .bad {{ color: #a11; }}
table {{ border-collapse: collapse; margin: 1em 0; }}
th, td {{ border: 1px solid #ccc; padding: 0.3em 0.7em; text-align: left; vertical-align: top; }}
th {{ background: #f3f3f3; font-weight: normal; }}
figure {{ margin: 1.5em 0; }} img {{ max-width: 100%; border: 1px solid #ddd; }}
</style></head><body>
<h1>weldtrack run: <span class="{'ok' if ok else 'bad'}" id="status">{e(status)}</span></h1>
<h2>Result</h2>
<table id="summary">
{tr(rows)}
</table>
<h2>Setup</h2>
<table id="setup">
{tr(setup)}
</table>
<h2>Plots</h2>
{''.join(figs)}
<p><small>Errors are measured against the simulator's true TCP during the weld, after the start ramp; the travel speed
error while cruising (docs/run.md). Written by scripts/plot_run.py from run.csv and run.json.</small></p>
</body></html>
"""
    with open(os.path.join(outdir, "report.html"), "w") as f:
        f.write(doc)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
