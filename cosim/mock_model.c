/* MODEL.md in C, behind the same FMI 2.0 interface as cosim/mockfmu.py's trivial mock.
 *
 * A test stand-in, not the product: it lets the Python master be checked against the golden
 * co-simulation (golden/README.md: RK4 plant with 1e-5 sub-steps, adaptive states advanced by one
 * explicit Euler step at t_k) before the Rust FMUs exist. Compiled by cosim/mockfmu.py with
 * -DIS_CONTROLLER=0/1 and a generated header "vr.h" that #defines VR_<name> (value reference of
 * <name> or of <name>[1]; the joints of a vector are consecutive), NR/NI/NB, GUID, START_VALUES.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#include "vr.h"

#define NJ 3
#define L_NODES 10

typedef struct {
    fmi2CallbackLogger log; fmi2ComponentEnvironment env; char name[64];
    double r[NR]; int i[NI]; int b[NB];
    double t, stop; int stop_defined; int failed;
    /* controller states */
    double W1[L_NODES][NJ], W2[L_NODES][NJ], Dr[NJ], Da[NJ];
    /* plant state */
    double x[9];
} M;

static void logmsg(M *m, fmi2Status st, const char *msg) {
    if (m->log) m->log(m->env, m->name, st, st >= fmi2Error ? "logStatusError" : "logStatusWarning", "%s", msg);
}
#define P(name) (m->r[VR_##name])
#define PJ(name, j) (m->r[VR_##name + (j)])

#if IS_CONTROLLER
/* ---------------------------------------------------------------- controller (MODEL.md 2) */
typedef struct { double e1[NJ], e2[NJ], e3[NJ], h1[L_NODES], h2[L_NODES]; } Cache;

static double sinc(double s) {
    if (fabs(s) < 1e-4) return 1.0 - s * s / 6.0 + s * s * s * s / 120.0;
    return sin(s) / s;
}

static void rbf(M *m, const double *z, int n, double *h) {
    double cmin = P(nn_center_min), cmax = P(nn_center_max), psi = P(nn_width);
    for (int j = 0; j < L_NODES; j++) {
        double c = cmin + (cmax - cmin) * j / (L_NODES - 1), d2 = 0;
        for (int k = 0; k < n; k++) d2 += (z[k] - c) * (z[k] - c);
        h[j] = exp(-d2 / (psi * psi));
    }
}

/* Outputs from the inputs at m->t; 1 (and a log line) if a joint left its bounds. */
static int outputs(M *m, Cache *cc) {
    double t = m->t, q[NJ], qd[NJ], I[NJ], alpha[NJ], e1[NJ], e2[NJ], xi[NJ], Td[NJ], taud[NJ];
    char msg[300];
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
            snprintf(msg, sizeof msg, "mock model controller: joint %d left its bounds at t = %g s: q = %g, bounds [%g, %g]",
                     j + 1, t, q[j], xd - kn, xd + km);
            logmsg(m, fmi2Error, msg); m->failed = 1; return 1;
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
        double wh = 0; for (int n = 0; n < L_NODES; n++) wh += m->W1[n][j] * h1[n];
        double taul = wh - m->Dr[j] * tanh(e2[j] / P(eta1)) - PJ(f_bar, j) * tanh(e2[j] / P(eta2));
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
        double wh = 0; for (int n = 0; n < L_NODES; n++) wh += m->W2[n][j] * h2[n];
        double u = wh - m->Da[j] * tanh(e3[j] / P(eta3)) - PJ(k3, j) * e3[j] - PJ(KN, j) * e2[j];
        PJ(u, j) = u; PJ(U, j) = PJ(u_M, j) * tanh(u / PJ(u_M, j)); PJ(e3, j) = e3[j];
        PJ(Dr_hat, j) = m->Dr[j]; PJ(Da_hat, j) = m->Da[j];
    }
    double n1 = 0, n2 = 0;
    for (int n = 0; n < L_NODES; n++) for (int j = 0; j < NJ; j++) { n1 += m->W1[n][j] * m->W1[n][j]; n2 += m->W2[n][j] * m->W2[n][j]; }
    P(W1_norm) = sqrt(n1); P(W2_norm) = sqrt(n2);
    if (cc) { memcpy(cc->e1, e1, sizeof e1); memcpy(cc->e2, e2, sizeof e2); memcpy(cc->e3, e3, sizeof e3);
              memcpy(cc->h1, h1, sizeof h1); memcpy(cc->h2, h2, sizeof h2); }
    return 0;
}

static void init_states(M *m) {
    for (int n = 0; n < L_NODES; n++) for (int j = 0; j < NJ; j++) { m->W1[n][j] = P(W1_0); m->W2[n][j] = P(W2_0); }
    for (int j = 0; j < NJ; j++) { m->Dr[j] = P(Dr_0); m->Da[j] = P(Da_0); }
}

/* One explicit Euler step of eq. (24) with everything at t_k. */
static int advance(M *m, double h) {
    Cache c;
    if (outputs(m, &c)) return 1;
    for (int j = 0; j < NJ; j++) {
        for (int n = 0; n < L_NODES; n++) {
            m->W1[n][j] += h * (-P(Gamma1) * (c.e2[j] * c.h1[n] + P(sigma1) * m->W1[n][j]));
            m->W2[n][j] += h * (-P(Gamma2) * (c.e3[j] * c.h2[n] + P(sigma2) * m->W2[n][j]));
        }
        m->Dr[j] += h * (c.e2[j] * tanh(c.e2[j] / P(eta1)) - P(sigma_r) * m->Dr[j]);
        m->Da[j] += h * (c.e3[j] * tanh(c.e3[j] / P(eta3)) - P(sigma_a) * m->Da[j]);
    }
    return 0;
}
static int refresh(M *m) { return outputs(m, NULL); }
#else
/* ---------------------------------------------------------------- plant (MODEL.md 1) */
static void deriv(M *m, double t, const double *x, double *dx) {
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
        double drj = m->b[VR_enable_dr] ? dr[j] : 0, daj = m->b[VR_enable_da] ? da[j] : 0, fj = m->b[VR_enable_f] ? f[j] : 0;
        dx[j] = qd[j];
        dx[3 + j] = (PJ(KN, j) * I[j] - drj - fj + PJ(f_ext, j) - Cqd[j] - G[j]) / Mq[j];
        dx[6 + j] = (PJ(U, j) - PJ(R, j) * I[j] - PJ(Ke, j) * qd[j] - daj) / PJ(La, j);
    }
}
static void init_states(M *m) {
    for (int j = 0; j < 3; j++) { m->x[j] = PJ(q0, j); m->x[3 + j] = PJ(qd0, j); m->x[6 + j] = PJ(I0, j); }
}
static void publish(M *m) {
    for (int j = 0; j < 3; j++) { PJ(q, j) = m->x[j]; PJ(qd, j) = m->x[3 + j]; PJ(I, j) = m->x[6 + j]; PJ(tau, j) = PJ(KN, j) * m->x[6 + j]; }
}
static int advance(M *m, double h) {
    int n = (int)ceil(h / 1e-5 - 1e-9); if (n < 1) n = 1;
    double dt = h / n, k1[9], k2[9], k3[9], k4[9], y[9];
    for (int s = 0; s < n; s++) {
        double t = m->t + s * dt;
        deriv(m, t, m->x, k1);
        for (int i = 0; i < 9; i++) y[i] = m->x[i] + dt / 2 * k1[i];
        deriv(m, t + dt / 2, y, k2);
        for (int i = 0; i < 9; i++) y[i] = m->x[i] + dt / 2 * k2[i];
        deriv(m, t + dt / 2, y, k3);
        for (int i = 0; i < 9; i++) y[i] = m->x[i] + dt * k3[i];
        deriv(m, t + dt, y, k4);
        for (int i = 0; i < 9; i++) m->x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    for (int i = 0; i < 9; i++) if (!isfinite(m->x[i])) { logmsg(m, fmi2Error, "mock model plant: non-finite state"); m->failed = 1; return 1; }
    publish(m);
    return 0;
}
static int refresh(M *m) { (void)m; return 0; }
#endif

/* ---------------------------------------------------------------- FMI 2.0 boilerplate */
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *f, fmi2Boolean vis, fmi2Boolean lo) {
    (void)res; (void)vis; (void)lo;
    if (!name || !f || !f->logger || type != fmi2CoSimulation || !guid || strcmp(guid, GUID)) return NULL;
    M *m = calloc(1, sizeof(M));
    m->log = f->logger; m->env = f->componentEnvironment; strncpy(m->name, name, 63);
    START_VALUES
    return m;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real t0, fmi2Boolean sd, fmi2Real t1) {
    M *m = c; (void)td; (void)tol; m->t = t0; m->stop_defined = sd; m->stop = t1; return fmi2OK; }
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    M *m = c; init_states(m);
#if !IS_CONTROLLER
    publish(m);
#endif
    return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    M *m = c;
    if (!m->failed && n && refresh(m)) return fmi2Error;
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NR) return fmi2Error; v[k] = m->r[vr[k]]; }
    return fmi2OK; }
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    M *m = c; if (m->failed) return fmi2Error;
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NR || !isfinite(v[k])) return fmi2Error; m->r[vr[k]] = v[k]; }
    return fmi2OK; }
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    M *m = c; for (size_t k = 0; k < n; k++) { if (vr[k] >= NI) return fmi2Error; v[k] = m->i[vr[k]]; } return fmi2OK; }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    M *m = c; for (size_t k = 0; k < n; k++) { if (vr[k] >= NI) return fmi2Error; m->i[vr[k]] = v[k]; } return fmi2OK; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    M *m = c; for (size_t k = 0; k < n; k++) { if (vr[k] >= NB) return fmi2Error; v[k] = m->b[vr[k]]; } return fmi2OK; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    M *m = c; for (size_t k = 0; k < n; k++) { if (vr[k] >= NB) return fmi2Error; m->b[vr[k]] = v[k]; } return fmi2OK; }
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean ns) {
    M *m = c; (void)ns; char msg[200];
    if (m->failed) return fmi2Error;
    double tol = 1e-9 * (fabs(m->t) > 1 ? fabs(m->t) : 1);
    if (fabs(t - m->t) > tol || !(h > 0) || (m->stop_defined && t + h > m->stop + tol)) {
        snprintf(msg, sizeof msg, "fmi2DoStep: bad time t = %.17g (expected %.17g), h = %g, stop = %g", t, m->t, h, m->stop);
        logmsg(m, fmi2Error, msg); return fmi2Error; }
    m->t = t;
    if (advance(m, h)) return fmi2Error;
    m->t = t + h;
    return fmi2OK; }

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) { (void)c; (void)on; (void)n; (void)cat; return fmi2OK; }
#define UNSUPPORTED(sig) sig { return fmi2Error; }
UNSUPPORTED(fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]))
UNSUPPORTED(fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]))
UNSUPPORTED(fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s))
UNSUPPORTED(fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s))
UNSUPPORTED(fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s))
UNSUPPORTED(fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n))
UNSUPPORTED(fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n))
UNSUPPORTED(fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s))
UNSUPPORTED(fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu, const fmi2ValueReference k[], size_t nk, const fmi2Real dk[], fmi2Real du[]))
UNSUPPORTED(fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]))
UNSUPPORTED(fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]))
UNSUPPORTED(fmi2Status fmi2CancelStep(fmi2Component c))
UNSUPPORTED(fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v))
UNSUPPORTED(fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v))
UNSUPPORTED(fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v))
UNSUPPORTED(fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v))
UNSUPPORTED(fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v))
