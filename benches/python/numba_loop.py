"""The sampled closed loop of case 1 written with numba: what a numerically minded user writes
instead of FMUs (row (f) of BENCHMARKS.md).

A line-by-line port of the Rust monolithic sampled loop (``system_tests::closed_loop::
sampled_step``), with the same zero-order hold and the same numerics:

* plant (``fmu_plant/model/src``): ``dynamics.rs`` (M, C q̇, G of docs/model.md §1.1, motors §1.2),
  ``disturbances.rs`` (d_r, d_a, f of 1.3), ``step.rs`` + ``integrator.rs`` (Dormand–Prince
  5(4), rtol = atol = 1e-10, max_substep = 1e-3, the same step-size controller: first sub-step
  min(h, max_substep), factor clamp(0.9 err^-1/5, 0.2, 5), no growth after a rejection, last
  sub-step stretched by up to 1 %, |q2| < π/2 − 1e-6 checked on every accepted sub-step);
* controller (``fmu_controller/model/src``): ``reference.rs`` (eq. (33)), ``barrier.rs`` and
  ``control.rs`` (eqs. (6), (10), (16)–(17), (20)–(21), the 0/0-free α and the gap form of the
  barrier trigonometry), ``rbf.rs`` (the 4-exponential recurrence), ``adaptation.rs``
  (ExactHold: the exact solution of eq. (24) with e2, e3, h1, h2 held).

Case-1 parameters are the FMU defaults (docs/model.md §2.8 and §3), set in :func:`case1`.
``tests/python/test_numba_loop.py`` checks the trajectory against the Rust sampled loop's CSV
(1e-6 in q). Run ``python benches/python/numba_loop.py`` for a timing of case 1.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numba import njit

# --- Dormand–Prince 5(4) tableau (integrator.rs) ---------------------------------------------
C2, C3, C4, C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
A21 = 1.0 / 5.0
A31, A32 = 3.0 / 40.0, 9.0 / 40.0
A41, A42, A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
A51, A52, A53, A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
A61, A62, A63, A64, A65 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0
B1, B3, B4, B5, B6 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
E1, E3, E4, E5, E6, E7 = (71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
                          22.0 / 525.0, -1.0 / 40.0)
SAFETY, MAX_GROWTH, MIN_SHRINK, NON_FINITE_SHRINK, STRETCH_TO_END = 0.9, 5.0, 0.2, 0.1, 1.01
MIN_SUBSTEP_ULPS = 64.0
MAX_SUBSTEP_ATTEMPTS = 1_000_000
EPS = 2.220446049250313e-16
Q2_LIMIT = math.pi / 2.0 - 1e-6

# --- barrier.rs ------------------------------------------------------------------------------
ONE_MINUS_SINC_SERIES = np.array([
    1.0 / 6.0, -1.0 / 120.0, 1.0 / 5040.0, -1.0 / 362_880.0, 1.0 / 39_916_800.0,
    -1.0 / 6_227_020_800.0, 1.0 / 1_307_674_368_000.0, -1.0 / 355_687_428_096_000.0,
    1.0 / 121_645_100_408_832_000.0,
])
EXP_ARG_MAX = 690.0
N_NODES = 10

# Status codes of the jitted functions (0 = ok).
OK, PLANT_FAILED, CONTROLLER_FAILED = 0, 1, 2


def case1():
    """(plant parameters, controller parameters, x0) of case 1: the FMU defaults."""
    plant = np.array([
        1.0, 0.2, 0.32, 9.81,          # m2, m3, L2, g
        1.6, 1.6, 1.6,                 # R
        0.0048, 0.0048, 0.0048,        # La
        0.19, 0.19, 0.19,              # Ke
        30.0, 30.0, 30.0,              # KN
        1e-10, 1e-10, 1e-3,            # rtol, atol, max_substep
        0.0, 0.0, 0.0,                 # f_ext
    ])
    ctrl = np.array([
        3.0, 3.0, 3.0,                 # 0  k1
        1.0, 1.0, 1.0,                 # 3  k2
        1.0, 1.0, 1.0,                 # 6  k3
        100.0, 100.0,                  # 9  Gamma1, Gamma2
        0.05, 0.05, 0.05, 0.05,        # 11 sigma1, sigma2, sigma_r, sigma_a
        0.1, 0.1, 0.1,                 # 15 eta1, eta2, eta3
        2.0, 2.0, 1.0,                 # 18 f_bar
        30.0, 30.0, 20.0,              # 21 tau_M
        30.0, 30.0, 20.0,              # 24 u_M
        30.0, 30.0, 30.0,              # 27 KN
        -3.0, 3.0, 10.0,               # 30 nn_center_min, nn_center_max, nn_width
        0.0, 0.8, 0.0,                 # 33 a_u
        1.8, 0.0, 0.6,                 # 36 a_l
        0.2, 0.2, 0.2,                 # 39 a_o
        1.0, 0.5, 0.2,                 # 42 traj_amp
        2.0, 1.0, 1.0,                 # 45 traj_freq
        0.2, 0.0, 0.0,                 # 48 traj_decay
    ])
    x0 = np.array([-1.8, 0.8, -0.6, 0.0, 0.0, 0.0, 0.1, 0.1, 0.1])
    return plant, ctrl, x0


# ============================================================================================
# Plant
# ============================================================================================


@njit(cache=True)
def derivative(p, t, x, u, out):
    """dynamics.rs::derivative, every disturbance on (case 1)."""
    m2, m3, l2, g = p[0], p[1], p[2], p[3]
    q1, q2, q3 = x[0], x[1], x[2]
    qd1, qd2, qd3 = x[3], x[4], x[5]
    s2 = math.sin(q2)
    c2 = math.cos(q2)
    radius = l2 + q3
    a = m2 * l2 * l2 / 3.0 + m3 * radius * radius
    in1, in2, in3 = a * c2 * c2, a, m3
    sin_t = math.sin(t)
    a_s2_c2 = a * s2 * c2
    m3_r = m3 * radius
    c2sq = c2 * c2
    cor1 = 2.0 * qd1 * (m3_r * c2sq * qd3 - a_s2_c2 * qd2)
    cor2 = a_s2_c2 * qd1 * qd1 + 2.0 * m3_r * qd2 * qd3
    cor3 = -m3_r * (c2sq * qd1 * qd1 + qd2 * qd2)
    gr2 = (m2 * l2 / 2.0 + m3 * radius) * g * c2
    gr3 = m3 * g * s2
    gf1 = p[13] * x[6] + p[19] - cor1 - 0.0
    gf2 = p[14] * x[7] + p[20] - cor2 - gr2
    gf3 = p[15] * x[8] + p[21] - cor3 - gr3
    # d_r = [2 sin t, 3 |q|, 6 |qd|]
    gf1 -= 2.0 * sin_t
    gf2 -= 3.0 * math.sqrt(q1 * q1 + q2 * q2 + q3 * q3)
    gf3 -= 6.0 * math.sqrt(qd1 * qd1 + qd2 * qd2 + qd3 * qd3)
    # f = [2 sin q1, 2 cos q2, sin q3]
    gf1 -= 2.0 * math.sin(q1)
    gf2 -= 2.0 * c2
    gf3 -= math.sin(q3)
    av1 = u[0] - p[4] * x[6] - p[10] * qd1
    av2 = u[1] - p[5] * x[7] - p[11] * qd2
    av3 = u[2] - p[6] * x[8] - p[12] * qd3
    # d_a = [e^-2t, 0.2 sin t, 0.5 e^-5t]
    decay = math.exp(-t)
    dsq = decay * decay
    av1 -= dsq
    av2 -= 0.2 * sin_t
    av3 -= 0.5 * dsq * dsq * decay
    out[0], out[1], out[2] = qd1, qd2, qd3
    out[3], out[4], out[5] = gf1 / in1, gf2 / in2, gf3 / in3
    out[6], out[7], out[8] = av1 / p[7], av2 / p[8], av3 / p[9]


@njit(cache=True)
def _state_ok(x):
    for k in range(9):
        if not math.isfinite(x[k]):
            return False
    return abs(x[1]) < Q2_LIMIT


@njit(cache=True)
def plant_step(p, t, h, x, u, K, y, ynew, err):
    """step.rs::step (integrator.rs::integrate): advances x in place from t to t + h.
    K (7 x 9), y, ynew, err (9) are work arrays. Returns 0, or 1 on a refusal/failure."""
    t_end = t + h
    if not (math.isfinite(t) and math.isfinite(h) and h > 0.0 and t_end > t):
        return PLANT_FAILED
    if not _state_ok(x):
        return PLANT_FAILED
    rtol, atol, max_substep = p[16], p[17], p[18]
    tt = t
    derivative(p, tt, x, u, K[0])
    dt = min(t_end - t, max_substep)
    just_rejected = False
    attempts = 0
    while True:
        if attempts >= MAX_SUBSTEP_ATTEMPTS:
            return PLANT_FAILED
        remaining = t_end - tt
        last = dt * STRETCH_TO_END >= remaining
        if last:
            dt = remaining
        # --- one Dormand–Prince sub-step (k1 = K[0]) ---
        for k in range(9):
            y[k] = x[k] + K[0, k] * (dt * A21)
        derivative(p, tt + C2 * dt, y, u, K[1])
        for k in range(9):
            y[k] = x[k] + (K[0, k] * A31 + K[1, k] * A32) * dt
        derivative(p, tt + C3 * dt, y, u, K[2])
        for k in range(9):
            y[k] = x[k] + (K[0, k] * A41 + K[1, k] * A42 + K[2, k] * A43) * dt
        derivative(p, tt + C4 * dt, y, u, K[3])
        for k in range(9):
            y[k] = x[k] + (K[0, k] * A51 + K[1, k] * A52 + K[2, k] * A53 + K[3, k] * A54) * dt
        derivative(p, tt + C5 * dt, y, u, K[4])
        for k in range(9):
            y[k] = x[k] + (K[0, k] * A61 + K[1, k] * A62 + K[2, k] * A63 + K[3, k] * A64
                           + K[4, k] * A65) * dt
        derivative(p, tt + dt, y, u, K[5])
        for k in range(9):
            ynew[k] = x[k] + (K[0, k] * B1 + K[2, k] * B3 + K[3, k] * B4 + K[4, k] * B5
                              + K[5, k] * B6) * dt
        derivative(p, tt + dt, ynew, u, K[6])
        for k in range(9):
            err[k] = (K[0, k] * E1 + K[2, k] * E3 + K[3, k] * E4 + K[4, k] * E5 + K[5, k] * E6
                      + K[6, k] * E7) * dt
        # --- scaled error (max norm) ---
        error = 0.0
        for k in range(9):
            scale = atol + rtol * max(abs(x[k]), abs(ynew[k]))
            ratio = abs(err[k]) / scale
            if not (math.isfinite(ratio) and math.isfinite(ynew[k])):
                error = math.nan
                break
            if ratio > error:
                error = ratio
        if error <= 1.0:
            tt = t_end if last else tt + dt
            for k in range(9):
                x[k] = ynew[k]
                K[0, k] = K[6, k]
            attempts += 1
            if not _state_ok(x):
                return PLANT_FAILED
            if last:
                return OK
            if error > 0.0:
                factor = min(SAFETY * error ** -0.2, MAX_GROWTH)
            else:
                factor = MAX_GROWTH
            if just_rejected:
                factor = min(factor, 1.0)
            just_rejected = False
            dt = min(dt * factor, max_substep)
        else:
            attempts += 1
            just_rejected = True
            if math.isfinite(error):
                factor = max(SAFETY * error ** -0.2, MIN_SHRINK)
            else:
                factor = NON_FINITE_SHRINK
            dt *= factor
            if dt < MIN_SUBSTEP_ULPS * EPS * max(abs(tt), 1.0):
                return PLANT_FAILED


# ============================================================================================
# Controller
# ============================================================================================


@njit(cache=True)
def one_minus_sinc(s):
    if abs(s) < 1.0:
        x = s * s
        acc = 0.0
        for j in range(8, -1, -1):
            acc = acc * x + ONE_MINUS_SINC_SERIES[j]
        return acc * x
    return 1.0 - math.sin(s) / s


@njit(cache=True)
def rbf_basis(z, c, out):
    """rbf.rs::rbf_basis: h_j = exp(-|Z - c_j 1|^2 / psi^2) by the 4-exponential recurrence."""
    width = c[32]
    cmin, cmax = c[30], c[31]
    m = z.shape[0]
    count = float(m)
    mean = 0.0
    for k in range(m):
        mean += z[k] / count
    spread = 0.0
    for k in range(m):
        spread += (z[k] - mean) * (z[k] - mean)
    spread_scaled = spread / width / width
    spacing = (cmax - cmin) / (N_NODES - 1)
    nearest = int(min(max((mean - cmin) / spacing + 0.5, 0.0), N_NODES - 0.5))
    delta = spacing / width
    offset = (mean - (cmin + spacing * nearest)) / width
    step = math.exp(-2.0 * count * delta * delta)
    out[nearest] = math.exp(-(spread_scaled + count * offset * offset))
    ratio_up = math.exp(count * delta * (2.0 * offset - delta))
    for j in range(nearest + 1, N_NODES):
        out[j] = out[j - 1] * ratio_up
        ratio_up *= step
    ratio_down = math.exp(-count * delta * (2.0 * offset + delta))
    for j in range(nearest - 1, -1, -1):
        out[j] = out[j + 1] * ratio_down
        ratio_down *= step
    for j in range(N_NODES):
        if math.isnan(out[j]):  # the direct formula (rbf_basis_direct)
            for jj in range(N_NODES):
                off = (mean - (cmin + spacing * jj)) / width
                out[jj] = math.exp(-(spread_scaled + count * off * off))
            break


@njit(cache=True)
def evaluate(c, t, x, W1, W2, dr, da, u_sat, e2, e3, h1, h2, sse2, sse3, z1, z2):
    """control.rs::evaluate with the built-in reference (reference.rs): writes U into u_sat and
    what the adaptation needs (e2, e3, h1, h2, tanh(e2/eta1), tanh(e3/eta3)). 0 or 2."""
    widening = math.exp(min(-t, EXP_ARG_MAX))
    alpha = np.empty(3)
    coupling = np.empty(3)
    for i in range(3):
        envelope = math.exp(min(-c[48 + i] * t, EXP_ARG_MAX))
        arg = c[45 + i] * t
        sn = math.sin(arg)
        cs = math.cos(arg)
        x_d = c[42 + i] * sn * envelope
        x_d_dot = c[42 + i] * envelope * (c[45 + i] * cs - c[48 + i] * sn)
        uw = c[33 + i] * widening
        lw = c[36 + i] * widening
        k_upper = uw + x_d + c[39 + i]
        k_lower = -lw + x_d - c[39 + i]
        k_upper_dot = -uw + x_d_dot
        k_lower_dot = lw + x_d_dot
        # joint_barrier
        e1 = x[i] - x_d
        k_m = k_upper - x_d
        k_n = x_d - k_lower
        if not (k_m > 0.0 and math.isfinite(k_m) and k_n > 0.0 and math.isfinite(k_n)):
            return CONTROLLER_FAILED
        if e1 > 0.0:
            k_b, k_b_dot = k_m, k_upper_dot - x_d_dot
        else:
            k_b, k_b_dot = k_n, x_d_dot - k_lower_dot
        xi = e1 / k_b
        if not abs(xi) < 1.0:
            return CONTROLLER_FAILED
        mag = abs(xi)
        gap = (1.0 - mag) * (1.0 + mag)
        sin_half = math.cos(math.pi / 2.0 * gap)
        cos_half = math.sin(math.pi / 2.0 * gap)
        s = math.pi * xi * xi
        if s < 1.0:
            oms = one_minus_sinc(s)
        else:
            oms = 1.0 - 2.0 * sin_half * cos_half / s
        alpha[i] = x_d_dot - c[i] * e1 + e1 * (k_b_dot / k_b) * oms
        coupling[i] = e1 * (1.0 / (cos_half * cos_half))
        if not (math.isfinite(alpha[i]) and math.isfinite(coupling[i])):
            return CONTROLLER_FAILED
    for i in range(3):
        e2[i] = x[3 + i] - alpha[i]
        z1[i], z1[3 + i], z1[6 + i] = x[i], x[3 + i], alpha[i]
    rbf_basis(z1, c, h1)
    eta1, eta2, eta3 = c[15], c[16], c[17]
    t_d = np.empty(3)
    for i in range(3):
        sse2[i] = math.tanh(e2[i] / eta1)
        s2 = sse2[i] if eta2 == eta1 else math.tanh(e2[i] / eta2)
        w1h = 0.0
        for j in range(N_NODES):
            w1h += W1[j, i] * h1[j]
        tau_l = w1h - dr[i] * sse2[i] - c[18 + i] * s2
        tau_d = (tau_l - c[3 + i] * e2[i] - coupling[i]) / c[27 + i]
        t_d[i] = c[21 + i] * math.tanh(tau_d / c[21 + i])
        e3[i] = x[6 + i] - t_d[i]
        z2[i], z2[3 + i], z2[6 + i], z2[9 + i], z2[12 + i] = x[i], x[3 + i], x[6 + i], alpha[i], t_d[i]
    rbf_basis(z2, c, h2)
    for i in range(3):
        sse3[i] = math.tanh(e3[i] / eta3)
        w2h = 0.0
        for j in range(N_NODES):
            w2h += W2[j, i] * h2[j]
        u = w2h - da[i] * sse3[i] - c[6 + i] * e3[i] - c[27 + i] * e2[i]
        u_sat[i] = c[24 + i] * math.tanh(u / c[24 + i])
        if not (math.isfinite(u_sat[i]) and math.isfinite(t_d[i])):
            return CONTROLLER_FAILED
    return OK


@njit(cache=True)
def _hold_factors(lam, h):
    y = lam * h
    decay = math.exp(-y)
    phi = -math.expm1(-y) / y if y > 0.0 else 1.0
    return decay, h * phi


@njit(cache=True)
def advance_adaptation(c, h, W1, W2, dr, da, e2, e3, h1, h2, sse2, sse3):
    """adaptation.rs::advance_adaptation, ExactHold, in place."""
    g1, g2 = c[9], c[10]
    s1, s2, sr, sa = c[11], c[12], c[13], c[14]
    lw1, lw2 = g1 * s1, g2 * s2
    d_w1, k_w1 = _hold_factors(lw1, h)
    if lw2 == lw1:
        d_w2, k_w2 = d_w1, k_w1
    else:
        d_w2, k_w2 = _hold_factors(lw2, h)
    d_dr, k_dr = _hold_factors(sr, h)
    if sa == sr:
        d_da, k_da = d_dr, k_dr
    else:
        d_da, k_da = _hold_factors(sa, h)
    gw1, gw2 = g1 * k_w1, g2 * k_w2
    for i in range(3):
        for j in range(N_NODES):
            W1[j, i] = W1[j, i] * d_w1 - (h1[j] * e2[i]) * gw1
            W2[j, i] = W2[j, i] * d_w2 - (h2[j] * e3[i]) * gw2
        dr[i] = dr[i] * d_dr + (e2[i] * sse2[i]) * k_dr
        da[i] = da[i] * d_da + (e3[i] * sse3[i]) * k_da


# ============================================================================================
# The sampled loop
# ============================================================================================


@njit(cache=True)
def run_sampled(p, c, x0, h, steps, record_every, times, qs):
    """system_tests::closed_loop::run_sampled: t_k = k h; the controller reads x(t_k), U is held
    over [t_k, t_k + h] while the plant integrates, the adaptive states advance with e2, e3,
    h1, h2 held. Records t_k and q(t_k) every ``record_every`` steps and at k = steps into
    ``times``/``qs``. Returns (rows, status, last k)."""
    x = x0.copy()
    W1 = np.full((N_NODES, 3), 0.1)
    W2 = np.full((N_NODES, 3), 0.1)
    dr = np.full(3, 0.1)
    da = np.full(3, 0.1)
    u_sat = np.zeros(3)
    e2, e3 = np.zeros(3), np.zeros(3)
    h1, h2 = np.zeros(N_NODES), np.zeros(N_NODES)
    sse2, sse3 = np.zeros(3), np.zeros(3)
    z1, z2 = np.zeros(9), np.zeros(15)
    K = np.zeros((7, 9))
    y, ynew, err = np.zeros(9), np.zeros(9), np.zeros(9)
    rows = 0
    for k in range(steps + 1):
        t = k * h
        if k == steps or k % record_every == 0:
            times[rows] = t
            qs[rows, 0], qs[rows, 1], qs[rows, 2] = x[0], x[1], x[2]
            rows += 1
        if k == steps:
            break
        st = evaluate(c, t, x, W1, W2, dr, da, u_sat, e2, e3, h1, h2, sse2, sse3, z1, z2)
        if st != OK:
            return rows, st, k
        st = plant_step(p, t, h, x, u_sat, K, y, ynew, err)
        if st != OK:
            return rows, st, k
        advance_adaptation(c, h, W1, W2, dr, da, e2, e3, h1, h2, sse2, sse3)
    return rows, OK, steps


def simulate(stop_time: float = 10.0, h: float = 1e-4, record_every: int | None = None):
    """Case 1 with the numba loop: (times, q (rows x 3), wall seconds of the jitted loop)."""
    p, c, x0 = case1()
    steps = int(round(stop_time / h))
    record_every = steps if record_every is None else max(1, record_every)
    n = steps // record_every + 2
    times = np.zeros(n)
    qs = np.zeros((n, 3))
    t0 = time.perf_counter()
    rows, status, k = run_sampled(p, c, x0, h, steps, record_every, times, qs)
    wall = time.perf_counter() - t0
    if status != OK:
        who = "plant" if status == PLANT_FAILED else "controller"
        raise RuntimeError(f"numba loop: the {who} failed at step {k} (t = {k * h:g} s)")
    return times[:rows], qs[:rows], wall


def warm_up() -> None:
    """Compile (or load from numba's cache) every jitted function."""
    simulate(stop_time=2e-4, h=1e-4)


if __name__ == "__main__":
    t0 = time.perf_counter()
    warm_up()
    print(f"compile/load: {time.perf_counter() - t0:.2f} s")
    tt, q, wall = simulate()
    print(f"case 1, {len(tt)} rows, loop {wall:.3f} s ({wall / 1e5 * 1e6:.2f} us/step); q(10) = {q[-1]}")
