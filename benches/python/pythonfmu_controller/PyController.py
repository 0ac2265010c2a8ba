"""The neural adaptive barrier controller written in plain Python as a pythonfmu FMU: what a user
without this project would write (BENCHMARKS.md row (e)). Built by ``pythonfmu build -f
PyController.py`` (benches/python/e2e.py does it into target/fmu_benches/).

Same equations and case-1 parameters as ``controller_model`` (docs/model.md §2): built-in
reference and bounds of eq. (33), tangent barrier (6), virtual velocity (10) in its 0/0-free
form, desired current (16)-(17), voltage (20)-(21) with smooth saturation, RBF networks with
the direct formula h_j = exp(-|Z - c_j|^2/psi^2), and the adaptation laws (24) advanced over a
step by their exact solution with e2, e3, h1, h2 held (the FMU's default ExactHold). Only the
variables of the closed loop are exposed: inputs q, qd, I; output U (direct feedthrough: U is
recomputed when an input changed and U is read, or at fmi2DoStep).
"""

import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

N, L = 3, 10
K1, K2, K3 = (3.0,) * 3, (1.0,) * 3, (1.0,) * 3
GAMMA1 = GAMMA2 = 100.0
SIGMA1 = SIGMA2 = SIGMA_R = SIGMA_A = 0.05
ETA1 = ETA2 = ETA3 = 0.1
F_BAR = (2.0, 2.0, 1.0)
TAU_M = (30.0, 30.0, 20.0)
U_M = (30.0, 30.0, 20.0)
KN = (30.0,) * 3
CENTRES = [-3.0 + 6.0 * j / (L - 1) for j in range(L)]
PSI2 = 10.0 ** 2
A_U, A_L, A_O = (0.0, 0.8, 0.0), (1.8, 0.0, 0.6), (0.2,) * 3
AMP, FREQ, DECAY = (1.0, 0.5, 0.2), (2.0, 1.0, 1.0), (0.2, 0.0, 0.0)


def rbf(z):
    return [math.exp(-sum((zk - c) ** 2 for zk in z) / PSI2) for c in CENTRES]


def one_minus_sinc(s):
    if abs(s) < 1e-3:
        s2 = s * s
        return s2 / 6.0 - s2 * s2 / 120.0
    return 1.0 - math.sin(s) / s


class PyController(Fmi2Slave):
    author = "fmu-barrier-control benchmarks"
    description = "Neural adaptive barrier controller in plain Python (pythonfmu)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.q = [0.0] * N
        self.qd = [0.0] * N
        self.i = [0.0] * N
        self.U = [0.0] * N
        self.W1 = [[0.1] * N for _ in range(L)]
        self.W2 = [[0.1] * N for _ in range(L)]
        self.Dr = [0.1] * N
        self.Da = [0.1] * N
        self.time = 0.0
        self.dirty = True
        self.held = None
        for name, values in (("q", self.q), ("qd", self.qd), ("I", self.i)):
            for j in range(N):
                self.register_variable(Real(
                    f"{name}[{j + 1}]", causality=Fmi2Causality.input,
                    variability=Fmi2Variability.continuous,
                    getter=lambda v=values, j=j: v[j], setter=lambda x, v=values, j=j: self._set(v, j, x)))
        for j in range(N):
            self.register_variable(Real(
                f"U[{j + 1}]", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                getter=lambda j=j: self._outputs()[j]))

    def _set(self, values, j, x):
        values[j] = x
        self.dirty = True

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.time = start_time

    def _outputs(self):
        if self.dirty:
            self._evaluate(self.time)
            self.dirty = False
        return self.U

    def _evaluate(self, t):
        widen = math.exp(-t)
        alpha, coupling, e2 = [0.0] * N, [0.0] * N, [0.0] * N
        for j in range(N):
            env = math.exp(-DECAY[j] * t)
            s, c = math.sin(FREQ[j] * t), math.cos(FREQ[j] * t)
            xd = AMP[j] * s * env
            xdd = AMP[j] * env * (FREQ[j] * c - DECAY[j] * s)
            ku, kl = A_U[j] * widen + xd + A_O[j], -A_L[j] * widen + xd - A_O[j]
            kud, kld = -A_U[j] * widen + xdd, A_L[j] * widen + xdd
            e1 = self.q[j] - xd
            if e1 > 0.0:
                kb, kbd = ku - xd, kud - xdd
            else:
                kb, kbd = xd - kl, xdd - kld
            xi = e1 / kb
            if not abs(xi) < 1.0:
                raise RuntimeError(f"joint {j + 1} outside its bounds at t = {t}: xi = {xi}")
            half = math.pi * xi * xi / 2.0
            alpha[j] = xdd - K1[j] * e1 + e1 * (kbd / kb) * one_minus_sinc(2.0 * half)
            coupling[j] = e1 / math.cos(half) ** 2
            e2[j] = self.qd[j] - alpha[j]
        h1 = rbf(self.q + self.qd + alpha)
        sign2 = [math.tanh(e / ETA1) for e in e2]
        t_d, e3 = [0.0] * N, [0.0] * N
        for j in range(N):
            tau_l = sum(self.W1[k][j] * h1[k] for k in range(L)) - self.Dr[j] * sign2[j] - F_BAR[j] * sign2[j]
            tau_d = (tau_l - K2[j] * e2[j] - coupling[j]) / KN[j]
            t_d[j] = TAU_M[j] * math.tanh(tau_d / TAU_M[j])
            e3[j] = self.i[j] - t_d[j]
        h2 = rbf(self.q + self.qd + self.i + alpha + t_d)
        sign3 = [math.tanh(e / ETA3) for e in e3]
        for j in range(N):
            u = (sum(self.W2[k][j] * h2[k] for k in range(L)) - self.Da[j] * sign3[j]
                 - K3[j] * e3[j] - KN[j] * e2[j])
            self.U[j] = U_M[j] * math.tanh(u / U_M[j])
        self.held = (e2, e3, h1, h2, sign2, sign3)

    def do_step(self, current_time, step_size):
        self.time = current_time
        self._outputs()
        e2, e3, h1, h2, sign2, sign3 = self.held
        h = step_size

        def hold(lam):
            decay = math.exp(-lam * h)
            return decay, -math.expm1(-lam * h) / lam

        d1, g1 = hold(GAMMA1 * SIGMA1)
        d2, g2 = hold(GAMMA2 * SIGMA2)
        dr, gr = hold(SIGMA_R)
        da, ga = hold(SIGMA_A)
        for k in range(L):
            w1, w2 = self.W1[k], self.W2[k]
            for j in range(N):
                w1[j] = w1[j] * d1 - GAMMA1 * g1 * h1[k] * e2[j]
                w2[j] = w2[j] * d2 - GAMMA2 * g2 * h2[k] * e3[j]
        for j in range(N):
            self.Dr[j] = self.Dr[j] * dr + gr * e2[j] * sign2[j]
            self.Da[j] = self.Da[j] * da + ga * e3[j] * sign3[j]
        self.time = current_time + step_size
        self.dirty = True
        return True
