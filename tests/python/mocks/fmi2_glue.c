/* FMI 2.0 Co-Simulation functions shared by every mock model (mock.h): instance handling,
 * value access by value reference, DoStep's time rules (docs/interface.md: |t - t_k| <= 1e-9
 * max(1, |t|), h > 0, t + h <= stop), and fmi2Error for everything a mock does not support. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "mock.h"

void mock_error(Mock *m, const char *format, ...) {
    char msg[400];
    va_list args;
    va_start(args, format);
    vsnprintf(msg, sizeof msg, format, args);
    va_end(args);
    m->failed = 1;
    if (m->log) m->log(m->env, m->name, fmi2Error, "logStatusError", "%s", msg);
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *f, fmi2Boolean visible, fmi2Boolean logging_on) {
    (void)resources; (void)visible; (void)logging_on;
    if (!name || !f || !f->logger || type != fmi2CoSimulation || !guid || strcmp(guid, GUID)) return NULL;
    Mock *m = calloc(1, sizeof(Mock));
    if (!m) return NULL;
    m->state = calloc(1, model_state_size ? model_state_size : 1);
    if (!m->state) { free(m); return NULL; }
    m->log = f->logger;
    m->env = f->componentEnvironment;
    strncpy(m->name, name, sizeof m->name - 1);
    START_VALUES(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) {
    Mock *m = c;
    if (!m) return;
    free(m->state);
    free(m);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolerance_defined, fmi2Real tolerance,
                               fmi2Real start, fmi2Boolean stop_defined, fmi2Real stop) {
    Mock *m = c;
    (void)tolerance_defined; (void)tolerance;
    m->t = start;
    m->stop_defined = stop_defined;
    m->stop = stop;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return model_initialize(c) ? fmi2Error : fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2Error; }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Mock *m = c;
    if (!m->failed && n && model_outputs(m)) return fmi2Error;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] >= NR) return fmi2Error;
        v[k] = m->r[vr[k]];
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Mock *m = c;
    if (m->failed) return fmi2Error;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] >= NR) return fmi2Error;
        if (!isfinite(v[k])) {
            mock_error(m, "fmi2SetReal: value reference %u set to %g: not finite", vr[k], v[k]);
            return fmi2Error;
        }
        m->r[vr[k]] = v[k];
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Mock *m = c;
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NI) return fmi2Error; v[k] = m->i[vr[k]]; }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Mock *m = c;
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NI) return fmi2Error; m->i[vr[k]] = v[k]; }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    Mock *m = c;
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NB) return fmi2Error; v[k] = m->b[vr[k]]; }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    Mock *m = c;
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NB) return fmi2Error; m->b[vr[k]] = v[k]; }
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior_state) {
    Mock *m = c;
    (void)no_prior_state;
    if (m->failed) return fmi2Error;
    double tol = 1e-9 * (fabs(m->t) > 1 ? fabs(m->t) : 1);
    if (fabs(t - m->t) > tol || !(h > 0) || (m->stop_defined && t + h > m->stop + tol)) {
        mock_error(m, "fmi2DoStep: bad time t = %.17g (expected %.17g), h = %g, stop = %g", t, m->t, h, m->stop);
        return fmi2Error;
    }
    m->t = t;
    if (model_step(m, h)) return fmi2Error;
    m->t = t + h;
    return fmi2OK;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String categories[]) {
    (void)c; (void)on; (void)n; (void)categories;
    return fmi2OK;
}

#define UNSUPPORTED(signature) signature { return fmi2Error; }
UNSUPPORTED(fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]))
UNSUPPORTED(fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]))
UNSUPPORTED(fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s))
UNSUPPORTED(fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s))
UNSUPPORTED(fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s))
UNSUPPORTED(fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n))
UNSUPPORTED(fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n))
UNSUPPORTED(fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s))
UNSUPPORTED(fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                                    const fmi2ValueReference k[], size_t nk, const fmi2Real dk[],
                                                    fmi2Real du[]))
UNSUPPORTED(fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                   const fmi2Integer o[], const fmi2Real v[]))
UNSUPPORTED(fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                    const fmi2Integer o[], fmi2Real v[]))
UNSUPPORTED(fmi2Status fmi2CancelStep(fmi2Component c))
UNSUPPORTED(fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v))
UNSUPPORTED(fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v))
UNSUPPORTED(fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v))
UNSUPPORTED(fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v))
UNSUPPORTED(fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v))
