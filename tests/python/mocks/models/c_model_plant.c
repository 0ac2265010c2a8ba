/* docs/model.md §1 in C: the plant, an implementation independent of the Rust one. Classical
 * RK4 with sub-steps of at most 1e-5 s (the golden co-simulation's scheme); it ignores the
 * Rust plant's integrator parameters (rtol, atol, max_substep). */
#include <math.h>
#include "mock.h"

typedef struct { double x[9]; } State; /* q, qd, I */
const size_t model_state_size = sizeof(State);

static void deriv(Mock *m, double t, const double *x, double *dx) {
    const double *q = x, *qd = x + 3, *I = x + 6;
    double m2 = P(m2), m3 = P(m3), L2 = P(L2), g = P(g);
    double c2 = cos(q[1]), s2 = sin(q[1]), r = L2 + q[2], A = m2 * L2 * L2 / 3 + m3 * r * r;
    double Mq[3] = {A * c2 * c2, A, m3};
    double Cqd[3];
    Cqd[0] = (-A * s2 * c2 * qd[1] + m3 * r * c2 * c2 * qd[2]) * qd[0] + (-A * s2 * c2 * qd[0]) * qd[1] + (m3 * r * c2 * c2 * qd[0]) * qd[2];
    Cqd[1] = (A * s2 * c2 * qd[0]) * qd[0] + (m3 * r * qd[2]) * qd[1] + (m3 * r * qd[1]) * qd[2];
    Cqd[2] = (-m3 * r * c2 * c2 * qd[0]) * qd[0] + (-m3 * r * qd[1]) * qd[1];
    double G[3] = {0, (m2 * L2 / 2 + m3 * r) * g * c2, m3 * g * s2};
    double nq = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]), nqd = sqrt(qd[0] * qd[0] + qd[1] * qd[1] + qd[2] * qd[2]);
    double dr[3] = {2 * sin(t), 3 * nq, 6 * nqd}, da[3] = {exp(-2 * t), 0.2 * sin(t), 0.5 * exp(-5 * t)};
    double f[3] = {2 * sin(q[0]), 2 * cos(q[1]), sin(q[2])};
    for (int j = 0; j < 3; j++) {
        double drj = BOOL(enable_dr) ? dr[j] : 0, daj = BOOL(enable_da) ? da[j] : 0, fj = BOOL(enable_f) ? f[j] : 0;
        dx[j] = qd[j];
        dx[3 + j] = (PJ(KN, j) * I[j] - drj - fj + PJ(f_ext, j) - Cqd[j] - G[j]) / Mq[j];
        dx[6 + j] = (PJ(U, j) - PJ(R, j) * I[j] - PJ(Ke, j) * qd[j] - daj) / PJ(La, j);
    }
}

static void publish(Mock *m) {
    State *s = m->state;
    for (int j = 0; j < 3; j++) {
        PJ(q, j) = s->x[j]; PJ(qd, j) = s->x[3 + j]; PJ(I, j) = s->x[6 + j]; PJ(tau, j) = PJ(KN, j) * s->x[6 + j];
    }
}

int model_initialize(Mock *m) {
    State *s = m->state;
    for (int j = 0; j < 3; j++) { s->x[j] = PJ(q0, j); s->x[3 + j] = PJ(qd0, j); s->x[6 + j] = PJ(I0, j); }
    publish(m);
    return 0;
}

int model_outputs(Mock *m) { (void)m; return 0; }

int model_step(Mock *m, double h) {
    State *s = m->state;
    int n = (int)ceil(h / 1e-5 - 1e-9);
    if (n < 1) n = 1;
    double dt = h / n, k1[9], k2[9], k3[9], k4[9], y[9];
    for (int step = 0; step < n; step++) {
        double t = m->t + step * dt;
        deriv(m, t, s->x, k1);
        for (int i = 0; i < 9; i++) y[i] = s->x[i] + dt / 2 * k1[i];
        deriv(m, t + dt / 2, y, k2);
        for (int i = 0; i < 9; i++) y[i] = s->x[i] + dt / 2 * k2[i];
        deriv(m, t + dt / 2, y, k3);
        for (int i = 0; i < 9; i++) y[i] = s->x[i] + dt * k3[i];
        deriv(m, t + dt, y, k4);
        for (int i = 0; i < 9; i++) s->x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    for (int i = 0; i < 9; i++) {
        if (!isfinite(s->x[i])) { mock_error(m, "mock model plant: non-finite state at t = %g s", m->t + h); return 1; }
    }
    publish(m);
    return 0;
}
