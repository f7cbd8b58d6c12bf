#!/usr/bin/env python3
"""dob_stability.py — the sampled closed loop of one joint under the robust law
(firmware/wt_law.h, docs/dynamics.md §4.1), as a linear map, and its spectral
radius: which disturbance-observer rates ω_d stay stable when the true inertia
is k times the model's.

The loop, per period dt (1 kHz):
  - the plant: a pure inertia J = k·Ĵ driven by the motor torque through the
    armature's lag L/R (first order, 1.5 ms), the command held over the period
    (zero-order hold) after d periods of delay (d = 0: the in-process
    simulator, which applies a command over the period that follows its
    sample; d = 1: sample-compute-write);
  - the α-β velocity observer of wt_obs.h (both poles at e^(−ω_o dt),
    ω_o = 2π·60/s) on the position, fed forward with the last q̈_cmd;
  - the tracking law (PD with λ1 = 15, λ2 = 25/s, regulation);
  - the first-order observer δ̂ ← δ̂ + g((q̇ − q̇_prev)/dt − a_prev − δ̂),
    g = 1 − e^(−ω_d dt), on the α-β rate; the torque for q̈_cmd − δ̂.
The state is linear, so the map is built column by column and its
eigenvalues give the stability (|z| < 1). Needs numpy (scripts/requirements.txt).

    .venv/bin/python scripts/dob_stability.py            # the table of docs/dynamics.md
    .venv/bin/python scripts/dob_stability.py --k 2 --w 80 --d 1
"""
import argparse
import numpy as np

DT = 1e-3


def plant_map(tau_e, sub=100):
    """(A, B) of x = (q, q̇, τ) over one period with the command u held:
    q̈ = τ, τ' = (u − τ)/τe (unit inertia; the inertia ratio scales u)."""
    def f(x, u):
        return np.array([x[1], x[2], (u - x[2]) / tau_e])

    def run(x, u):
        h = DT / sub
        for _ in range(sub):
            k1 = f(x, u); k2 = f(x + h / 2 * k1, u); k3 = f(x + h / 2 * k2, u); k4 = f(x + h * k3, u)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return x
    A = np.column_stack([run(np.eye(3)[i], 0.0) for i in range(3)])
    B = run(np.zeros(3), 1.0)
    return A, B


def spectral_radius(w_dob, k, d, l1=15.0, l2=25.0, w_obs=2 * np.pi * 60, tau_e=1.5e-3):
    A, B = plant_map(tau_e)
    p = np.exp(-w_obs * DT)
    al, be = 1 - p * p, (1 - p) ** 2
    g = 1 - np.exp(-w_dob * DT)
    kp, kd = l1 * l2, l1 + l2
    nh = d + 1  # commands in flight

    def step(x):
        pl, oq, oqd, vprev, dh, aprev, hist = x[0:3], x[3], x[4], x[5], x[6], x[7], x[8:8 + nh]
        # α-β observer (wt_obs.h), fed forward with the last q̈_cmd
        qp = oq + DT * oqd + 0.5 * DT * DT * aprev
        qdp = oqd + DT * aprev
        r = pl[0] - qp
        oq, oqd = qp + al * r, qdp + be / DT * r
        # the observer of wt_law.h (first order), a = the last torque's acceleration
        if w_dob > 0:
            dh = dh + g * ((oqd - vprev) / DT - hist[0] - dh)
        vprev = oqd
        qcmd = -kp * oq - kd * oqd
        qff = qcmd - dh
        hist = np.concatenate([[qff], hist[:-1]])
        pl = A @ pl + B * (hist[d] / k)
        return np.concatenate([pl, [oq, oqd, vprev, dh, qcmd], hist])

    n = 8 + nh
    M = np.column_stack([step(np.eye(n)[i]) for i in range(n)])
    return max(abs(np.linalg.eigvals(M)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--k", type=float, help="true/model inertia")
    ap.add_argument("--w", type=float, help="observer rate ω_d, 1/s")
    ap.add_argument("--d", type=int, default=1, help="delay, periods")
    a = ap.parse_args()
    if a.k is not None and a.w is not None:
        rho = spectral_radius(a.w, a.k, a.d)
        print(f"k {a.k:g}, ω_d {a.w:g}/s, d {a.d}: spectral radius {rho:.5f} ({'stable' if rho < 1 else 'UNSTABLE'})")
        return
    ws = [20, 40, 60, 80, 100, 120, 140, 160, 200]
    print("largest stable ω_d (1/s) on the grid", ws)
    for d in (0, 1):
        row = []
        for k in (0.3, 0.4, 0.5, 0.7, 1, 2, 5):
            best = 0
            for w in ws:
                if spectral_radius(w, k, d) < 1:
                    best = w
                else:
                    break
            row.append(f"k={k:g}: {best}")
        print(f"  d = {d}: " + ", ".join(row))
    for d in (0, 1):
        kmax = 0
        for k in np.arange(1, 20.01, 0.5):
            if spectral_radius(80, k, d) < 1:
                kmax = k
            else:
                break
        print(f"  ω_d = 80/s, d = {d}: stable up to k = {kmax:g} (step 0.5)")


if __name__ == "__main__":
    main()
