#!/usr/bin/env python3
"""Independent reference for the plant's open-loop trajectory (docs/model.md §1).

The equations below are transcribed from docs/model.md §1 and
docs/interface.md (sign of f_ext) directly, without looking at the Rust code: M, C and G are
assembled as full matrices and the acceleration is found with numpy.linalg.solve, so this is
a different computation from the Rust one (which uses the diagonal of M and C q̇ in closed form).

The input U (and f_ext) is piecewise constant over segments of 10 ms, exactly what an FMI
master's zero-order hold produces; each segment is integrated separately with scipy's
solve_ivp (DOP853, rtol 1e-12, atol 1e-14), so no step straddles an input jump.

Output (committed as test data; the Rust test `open_loop_reference.rs` reads it):
  open_loop_<scenario>.csv   time, q1..3, qd1..3, I1..3 every 1 ms from 0 to 0.2 s
  open_loop_inputs.csv       scenario, segment start time, U1..3, f_ext1..3

Generated with Python 3, numpy 2.4.6, scipy 1.17.1. Accuracy of the reference: DOP853 at
rtol 1e-10/atol 1e-12 agrees with it to 1.2e-9, Radau at rtol 1e-11/atol 1e-13 to 1.7e-11
(max abs over all states and rows), so it is good to ~1e-11.

Regenerate (CI does not; numpy and scipy are needed):
  python3 -m venv /tmp/pyref && /tmp/pyref/bin/pip install numpy scipy
  /tmp/pyref/bin/python generate_open_loop_reference.py
"""
import csv
import math
import os

import numpy as np
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))

# Paper values, docs/model.md §1.1 and §1.2.
m1, m2, m3 = 2.0, 1.0, 0.2
L1, L2 = 0.35, 0.32
g = 9.81
R = np.array([1.6, 1.6, 1.6])
La = np.array([0.0048, 0.0048, 0.0048])
Ke = np.array([0.19, 0.19, 0.19])
KN = np.array([30.0, 30.0, 30.0])

SEGMENT = 0.01  # s, input hold length
T_END = 0.2  # s
OUTPUT_EVERY = 0.001  # s

# Held inputs per 10 ms segment: a few volts, changing sign. Joint 3 gets a +3 V bias: the
# disturbance -d_r,3 = -6 |qd| always pushes the slider inwards (open-loop unstable), and the
# bias keeps q3 within [-0.75, -0.5] m over the 0.2 s, so the test compares moderate values.
U_SCHEDULE = [
    [2.0, -1.0, 4.5],
    [3.0, 1.5, 1.0],
    [-2.5, 2.0, 4.0],
    [-3.0, -2.0, 5.5],
    [1.0, -1.5, 2.0],
    [4.0, 0.5, 3.5],
    [-1.0, 2.5, 0.0],
    [0.5, -2.5, 6.0],
    [-4.0, 1.0, 2.5],
    [2.5, -0.5, 5.0],
    [1.5, 3.0, 0.5],
    [-2.0, -3.0, 4.5],
    [3.5, 1.0, 1.5],
    [-3.5, -1.0, 4.0],
    [0.0, 2.0, 5.0],
    [2.0, -2.0, 1.0],
    [-1.5, 1.5, 3.0],
    [1.0, -1.0, 6.5],
    [-2.5, 0.5, -0.5],
    [3.0, -0.5, 4.0],
]
# Scenario "fext": the same U plus a held external force, to pin the sign of f_ext.
FEXT_SCHEDULE = [
    [0.5 * math.sin(1.3 * k), 0.8 * math.cos(0.7 * k), 0.3 * math.sin(0.9 * k + 0.5)] for k in range(20)
]

X0 = np.array([-1.8, 0.8, -0.6, 0.0, 0.0, 0.0, 0.1, 0.1, 0.1])  # case 1, docs/model.md §3


def inertia(q):
    c2 = math.cos(q[1])
    r = L2 + q[2]
    A = m2 * L2**2 / 3.0 + m3 * r**2
    return np.diag([A * c2**2, A, m3])


def coriolis(q, qd):
    s2, c2 = math.sin(q[1]), math.cos(q[1])
    r = L2 + q[2]
    A = m2 * L2**2 / 3.0 + m3 * r**2
    C = np.zeros((3, 3))
    C[0, 0] = -A * s2 * c2 * qd[1] + m3 * r * c2**2 * qd[2]
    C[0, 1] = -A * s2 * c2 * qd[0]
    C[0, 2] = m3 * r * c2**2 * qd[0]
    C[1, 0] = A * s2 * c2 * qd[0]
    C[1, 1] = m3 * r * qd[2]
    C[1, 2] = m3 * r * qd[1]
    C[2, 0] = -m3 * r * c2**2 * qd[0]
    C[2, 1] = -m3 * r * qd[1]
    C[2, 2] = 0.0
    return C


def gravity(q):
    r = L2 + q[2]
    return np.array([0.0, (m2 * L2 / 2.0 + m3 * r) * g * math.cos(q[1]), m3 * g * math.sin(q[1])])


def d_r(t, q, qd):
    return np.array([2.0 * math.sin(t), 3.0 * np.linalg.norm(q), 6.0 * np.linalg.norm(qd)])


def d_a(t):
    return np.array([math.exp(-2.0 * t), 0.2 * math.sin(t), 0.5 * math.exp(-5.0 * t)])


def f_env(q):
    return np.array([2.0 * math.sin(q[0]), 2.0 * math.cos(q[1]), math.sin(q[2])])


def rhs(t, x, U, f_ext):
    q, qd, I = x[0:3], x[3:6], x[6:9]
    tau = KN * I
    generalized = tau - d_r(t, q, qd) - f_env(q) + f_ext - coriolis(q, qd) @ qd - gravity(q)
    qdd = np.linalg.solve(inertia(q), generalized)
    Idot = (U - R * I - Ke * qd - d_a(t)) / La
    return np.concatenate([qd, qdd, Idot])


def simulate(fext_schedule):
    x = X0.copy()
    rows = [[0.0] + list(x)]
    per_segment = int(round(SEGMENT / OUTPUT_EVERY))
    for k, U in enumerate(U_SCHEDULE):
        t0, t1 = k * SEGMENT, (k + 1) * SEGMENT
        t_eval = [t0 + j * OUTPUT_EVERY for j in range(1, per_segment)] + [t1]
        sol = solve_ivp(
            rhs,
            (t0, t1),
            x,
            method="DOP853",
            rtol=1e-12,
            atol=1e-14,
            t_eval=t_eval,
            args=(np.array(U), np.array(fext_schedule[k])),
        )
        if not sol.success:
            raise RuntimeError(sol.message)
        for j, t in enumerate(sol.t):
            rows.append([round(t, 12)] + list(sol.y[:, j]))
        x = sol.y[:, -1].copy()
    return rows


def write_trajectory(name, rows):
    path = os.path.join(HERE, f"open_loop_{name}.csv")
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["time", "q1", "q2", "q3", "qd1", "qd2", "qd3", "I1", "I2", "I3"])
        for row in rows:
            w.writerow([f"{row[0]:.6f}"] + [repr(float(v)) for v in row[1:]])
    return path


def main():
    zero = [[0.0, 0.0, 0.0]] * len(U_SCHEDULE)
    scenarios = {"zero_fext": zero, "fext": FEXT_SCHEDULE}
    with open(os.path.join(HERE, "open_loop_inputs.csv"), "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["scenario", "t_start", "U1", "U2", "U3", "f_ext1", "f_ext2", "f_ext3"])
        for name, fext in scenarios.items():
            for k, U in enumerate(U_SCHEDULE):
                w.writerow([name, f"{k * SEGMENT:.6f}"] + [repr(float(v)) for v in U + list(fext[k])])
    for name, fext in scenarios.items():
        rows = simulate(fext)
        path = write_trajectory(name, rows)
        last = rows[-1]
        print(f"{path}: {len(rows)} rows; x(0.2) = {np.array(last[1:])}")
        xs = np.array([r[1:] for r in rows])
        print("  max |q2| =", np.abs(xs[:, 1]).max(), " q3 range", xs[:, 2].min(), xs[:, 2].max(),
              " max |qd| =", np.abs(xs[:, 3:6]).max(), " max |I| =", np.abs(xs[:, 6:9]).max())


if __name__ == "__main__":
    main()
