#!/usr/bin/env python3
"""plot_run.py RUN.csv OUTDIR — the plots `weldtrack run --out DIR` writes.

Reads the per-cycle CSV of a run (columns by name, see docs/run.md) and
writes, with matplotlib (Agg, no display needed):
  path3d.png    desired vs actual TCP path in 3-D (weld phase highlighted)
  error.png     position (and orientation) tracking error over time,
                and the travel speed against its setpoint
  voltages.png  joint voltages, with the supply limits
  force.png     normal force vs setpoint (force mode only)
The error panels show the weld phase after the start ramp (the CSV's weld
column): the approach moves are not tracking errors.
Exit 0 on success, 2 on a bad or empty CSV (message names the problem).
"""
import csv
import sys


def fail(msg):
    print(f"plot_run: {msg}", file=sys.stderr)
    sys.exit(2)


def main(argv):
    if len(argv) != 3:
        fail("usage: plot_run.py RUN.csv OUTDIR")
    path, outdir = argv[1], argv[2]
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if not rows:
        fail(f"{path}: no data rows")
    need = ["t", "xd", "yd", "zd", "x", "y", "z", "err_pos_m", "speed_m_s", "speed_set_m_s", "weld"]
    missing = [c for c in need if c not in rows[0]]
    if missing:
        fail(f"{path}: missing columns {', '.join(missing)}")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def col(name):
        return [float(r[name]) for r in rows]

    t = col("t")
    weld = [int(r["weld"]) for r in rows]
    xd, yd, zd = col("xd"), col("yd"), col("zd")
    x, y, z = col("x"), col("y"), col("z")

    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(111, projection="3d")
    nan = float("nan")
    arc = [int(r["arc"]) for r in rows]
    mask = lambda v: [a if w else nan for a, w in zip(v, arc)]
    ax.plot(mask(xd), mask(yd), mask(zd), "k--", lw=1, label="desired (seam)")
    ax.plot(x, y, z, "b-", lw=0.8, label="actual (whole run)")
    wx = [v for v, w in zip(x, weld) if w]
    if wx:
        ax.plot(wx, [v for v, w in zip(y, weld) if w], [v for v, w in zip(z, weld) if w],
                "r-", lw=1.5, label="actual, arc on")
    ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]"); ax.set_zlabel("z [m]")
    ax.legend(loc="upper left")
    ax.set_title("TCP path")
    fig.tight_layout()
    fig.savefig(f"{outdir}/path3d.png", dpi=110)
    plt.close(fig)

    has_ori = "err_ori_rad" in rows[0] and any(float(r["err_ori_rad"]) != 0.0 for r in rows)
    nan = float("nan")
    def weld_only(name):
        return [float(r[name]) if w else nan for r, w in zip(rows, weld)]
    fig, axs = plt.subplots(3 if has_ori else 2, 1, figsize=(8, 7), sharex=True)
    axs[0].plot(t, [1e3 * v for v in weld_only("err_pos_m")], "b-", lw=0.8)
    axs[0].set_ylabel("position error [mm]\n(weld, after the start ramp)")
    axs[0].grid(True)
    k = 1
    if has_ori:
        axs[1].plot(t, [1e3 * v for v in weld_only("err_ori_rad")], "g-", lw=0.8)
        axs[1].set_ylabel("orientation error [mrad]")
        axs[1].grid(True)
        k = 2
    axs[k].plot(t, [1e3 * v for v in col("speed_m_s")], "b-", lw=0.8, label="travel speed")
    axs[k].plot(t, [1e3 * v for v in col("speed_set_m_s")], "k--", lw=1, label="setpoint")
    axs[k].set_ylabel("speed [mm/s]")
    axs[k].set_xlabel("t [s]")
    axs[k].legend()
    axs[k].grid(True)
    fig.suptitle("Tracking")
    fig.tight_layout()
    fig.savefig(f"{outdir}/error.png", dpi=110)
    plt.close(fig)

    ucols = [c for c in rows[0] if c.startswith("u") and c[1:].isdigit()]
    fig, ax = plt.subplots(figsize=(8, 4))
    for c in ucols:
        ax.plot(t, col(c), lw=0.8, label=f"joint {int(c[1:]) + 1}")
    if "supply_V" in rows[0]:
        s = float(rows[0]["supply_V"])
        ax.axhline(s, color="r", ls=":", lw=1)
        ax.axhline(-s, color="r", ls=":", lw=1, label="supply")
    ax.set_xlabel("t [s]"); ax.set_ylabel("voltage [V]")
    ax.legend(ncol=4, fontsize=8)
    ax.grid(True)
    ax.set_title("Joint voltages")
    fig.tight_layout()
    fig.savefig(f"{outdir}/voltages.png", dpi=110)
    plt.close(fig)

    if "force_set_N" in rows[0] and any(float(r["force_set_N"]) > 0 for r in rows):
        fig, ax = plt.subplots(figsize=(8, 3.5))
        ax.plot(t, col("force_N"), "b-", lw=0.8, label="measured")
        ax.plot(t, col("force_set_N"), "k--", lw=1, label="setpoint")
        ax.set_xlabel("t [s]"); ax.set_ylabel("normal force [N]")
        ax.legend(); ax.grid(True)
        fig.tight_layout()
        fig.savefig(f"{outdir}/force.png", dpi=110)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
