/* docs/model.md §2 in C: the controller, an implementation independent of the Rust one.
 * Outputs from the inputs held at m->t; the adaptive states advance over a step by
 * adaptation_method: 0 = the exact solution of their dynamics with e2, e3, h1, h2 held over
 * the step, 1 = one explicit Euler step at the step's start (the golden co-simulation). */
#include <math.h>
#include <string.h>
#include "mock.h"

#define NJ 3
#define L_NODES 10

typedef struct { double W1[L_NODES][NJ], W2[L_NODES][NJ], Dr[NJ], Da[NJ]; } State;
const size_t model_state_size = sizeof(State);

/* What a step needs from the output evaluation at its start. */
typedef struct { double e2[NJ], e3[NJ], h1[L_NODES], h2[L_NODES]; } Held;

static double sinc(double s) {
    if (fabs(s) < 1e-4) return 1.0 - s * s / 6.0 + s * s * s * s / 120.0;
    return sin(s) / s;
}

static void rbf(Mock *m, const double *z, int n, double *h) {
    double cmin = P(nn_center_min), cmax = P(nn_center_max), psi = P(nn_width);
    for (int j = 0; j < L_NODES; j++) {
        double c = cmin + (cmax - cmin) * j / (L_NODES - 1), d2 = 0;
        for (int k = 0; k < n; k++) d2 += (z[k] - c) * (z[k] - c);
        h[j] = exp(-d2 / (psi * psi));
    }
}

/* Outputs from the inputs at m->t; 1 (and a log line) if a joint left its bounds. */
static int evaluate(Mock *m, Held *held) {
    State *s = m->state;
    double t = m->t, q[NJ], qd[NJ], I[NJ], alpha[NJ], e1[NJ], e2[NJ], xi[NJ], Td[NJ], taud[NJ];
    for (int j = 0; j < NJ; j++) { q[j] = PJ(q, j); qd[j] = PJ(qd, j); I[j] = PJ(I, j); }
    for (int j = 0; j < NJ; j++) {
        double A = PJ(traj_amp, j), w = PJ(traj_freq, j), dcy = PJ(traj_decay, j), ed = exp(-dcy * t);
        double xd = A * sin(w * t) * ed, xdd = A * (w * cos(w * t) - dcy * sin(w * t)) * ed;
        double et = exp(-t);
        double km = PJ(a_u, j) * et + PJ(a_o, j), kmd = -PJ(a_u, j) * et;
        double kn = PJ(a_l, j) * et + PJ(a_o, j), knd = -PJ(a_l, j) * et;
        e1[j] = q[j] - xd;
        double kb = e1[j] > 0 ? km : kn, kbd = e1[j] > 0 ? kmd : knd;
        xi[j] = e1[j] / kb;
        if (!(fabs(xi[j]) < 1.0)) {
            mock_error(m, "mock model controller: joint %d left its bounds at t = %g s: q = %g, bounds [%g, %g]",
                       j + 1, t, q[j], xd - kn, xd + km);
            return 1;
        }
        alpha[j] = xdd - PJ(k1, j) * e1[j] + e1[j] * (kbd / kb) * (1.0 - sinc(M_PI * xi[j] * xi[j]));
        e2[j] = qd[j] - alpha[j];
        PJ(x_d, j) = xd; PJ(k_upper, j) = xd + km; PJ(k_lower, j) = xd - kn;
        PJ(e1, j) = e1[j]; PJ(xi, j) = xi[j]; PJ(alpha, j) = alpha[j]; PJ(e2, j) = e2[j];
    }
    double z1[9], h1[L_NODES];
    for (int j = 0; j < NJ; j++) { z1[j] = q[j]; z1[3 + j] = qd[j]; z1[6 + j] = alpha[j]; }
    rbf(m, z1, 9, h1);
    for (int j = 0; j < NJ; j++) {
        double wh = 0; for (int n = 0; n < L_NODES; n++) wh += s->W1[n][j] * h1[n];
        double taul = wh - s->Dr[j] * tanh(e2[j] / P(eta1)) - PJ(f_bar, j) * tanh(e2[j] / P(eta2));
        double c = cos(M_PI * xi[j] * xi[j] / 2), Xi = e1[j] / (c * c);
        taud[j] = (taul - PJ(k2, j) * e2[j] - Xi) / PJ(KN, j);
        Td[j] = PJ(tau_M, j) * tanh(taud[j] / PJ(tau_M, j));
        PJ(tau_d, j) = taud[j]; PJ(T_d, j) = Td[j];
    }
    double z2[15], h2[L_NODES], e3[NJ];
    for (int j = 0; j < NJ; j++) { z2[j] = q[j]; z2[3 + j] = qd[j]; z2[6 + j] = I[j]; z2[9 + j] = alpha[j]; z2[12 + j] = Td[j]; }
    rbf(m, z2, 15, h2);
    for (int j = 0; j < NJ; j++) {
        e3[j] = I[j] - Td[j];
        double wh = 0; for (int n = 0; n < L_NODES; n++) wh += s->W2[n][j] * h2[n];
        double u = wh - s->Da[j] * tanh(e3[j] / P(eta3)) - PJ(k3, j) * e3[j] - PJ(KN, j) * e2[j];
        PJ(u, j) = u; PJ(U, j) = PJ(u_M, j) * tanh(u / PJ(u_M, j)); PJ(e3, j) = e3[j];
        PJ(Dr_hat, j) = s->Dr[j]; PJ(Da_hat, j) = s->Da[j];
    }
    double n1 = 0, n2 = 0;
    for (int n = 0; n < L_NODES; n++) for (int j = 0; j < NJ; j++) { n1 += s->W1[n][j] * s->W1[n][j]; n2 += s->W2[n][j] * s->W2[n][j]; }
    P(W1_norm) = sqrt(n1); P(W2_norm) = sqrt(n2);
    if (held) { memcpy(held->e2, e2, sizeof e2); memcpy(held->e3, e3, sizeof e3);
                memcpy(held->h1, h1, sizeof h1); memcpy(held->h2, h2, sizeof h2); }
    return 0;
}

int model_initialize(Mock *m) {
    State *s = m->state;
    if (INT(adaptation_method) != 0 && INT(adaptation_method) != 1) {
        mock_error(m, "mock model controller: adaptation_method = %d, must be 0 (exact hold) or 1 (explicit Euler)",
                   INT(adaptation_method));
        return 1;
    }
    for (int n = 0; n < L_NODES; n++) for (int j = 0; j < NJ; j++) { s->W1[n][j] = P(W1_0); s->W2[n][j] = P(W2_0); }
    for (int j = 0; j < NJ; j++) { s->Dr[j] = P(Dr_0); s->Da[j] = P(Da_0); }
    return 0;
}

int model_outputs(Mock *m) { return evaluate(m, NULL); }

/* x' = -lambda x + f with f held over h: x(h) = x decay + f gain, decay = e^(-lambda h),
 * gain = (1 - decay)/lambda written as -expm1(-lambda h)/lambda (no cancellation). */
static void hold(double lambda, double h, double *decay, double *gain) {
    double y = lambda * h;
    *decay = exp(-y);
    *gain = y > 0 ? -expm1(-y) / lambda : h;
}

int model_step(Mock *m, double h) {
    State *s = m->state;
    Held c;
    if (evaluate(m, &c)) return 1;
    if (INT(adaptation_method) == 1) { /* eq. (24) by one explicit Euler step at t_k */
        for (int j = 0; j < NJ; j++) {
            for (int n = 0; n < L_NODES; n++) {
                s->W1[n][j] += h * (-P(Gamma1) * (c.e2[j] * c.h1[n] + P(sigma1) * s->W1[n][j]));
                s->W2[n][j] += h * (-P(Gamma2) * (c.e3[j] * c.h2[n] + P(sigma2) * s->W2[n][j]));
            }
            s->Dr[j] += h * (c.e2[j] * tanh(c.e2[j] / P(eta1)) - P(sigma_r) * s->Dr[j]);
            s->Da[j] += h * (c.e3[j] * tanh(c.e3[j] / P(eta3)) - P(sigma_a) * s->Da[j]);
        }
        return 0;
    }
    /* eq. (24) solved exactly with e2, e3, h1, h2 held: W1' = -Gamma1 sigma1 W1 - Gamma1 e2 h1, etc. */
    double d1, g1, d2, g2, dr, gr, da, ga;
    hold(P(Gamma1) * P(sigma1), h, &d1, &g1);
    hold(P(Gamma2) * P(sigma2), h, &d2, &g2);
    hold(P(sigma_r), h, &dr, &gr);
    hold(P(sigma_a), h, &da, &ga);
    for (int j = 0; j < NJ; j++) {
        for (int n = 0; n < L_NODES; n++) {
            s->W1[n][j] = s->W1[n][j] * d1 - P(Gamma1) * c.e2[j] * c.h1[n] * g1;
            s->W2[n][j] = s->W2[n][j] * d2 - P(Gamma2) * c.e3[j] * c.h2[n] * g2;
        }
        s->Dr[j] = s->Dr[j] * dr + c.e2[j] * tanh(c.e2[j] / P(eta1)) * gr;
        s->Da[j] = s->Da[j] * da + c.e3[j] * tanh(c.e3[j] / P(eta3)) * ga;
    }
    return 0;
}
