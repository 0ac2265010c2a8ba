/* A tracing and fault-injecting shim for an FMI 2.0 Co-Simulation FMU (test tool, not product).
 *
 * tests/python/interop_tools.py compiles this file as binaries/linux64/<id>.so of a copy of an
 * FMU whose real binary is renamed to binaries/linux64/<id>.traced.so. Every fmi2* call is
 * forwarded to the real binary; the component pointer is the real one.
 *
 * Environment (read again at every fmi2Instantiate, so one process can run several set-ups):
 *   FMU_TRACE=<file>        append one line per call to <file> (time, instance, function, args,
 *                           status). At most FMU_TRACE_MAX lines per instance (default 400),
 *                           then only the DoStep count and the last calls' summary at FreeInstance.
 *   FMU_INJECT=<id>:<function>:<t>:<status>[:<count>]
 *                           from the first <function> (DoStep, GetReal or SetReal) call of an
 *                           instance of model <id> at time >= <t> on, return <status> (1 Warning,
 *                           2 Discard, 3 Error, 4 Fatal) without forwarding the call, for at most
 *                           <count> calls (default: every call from then on). DoStep's time is its
 *                           currentCommunicationPoint; GetReal/SetReal use the last DoStep's end.
 *                           The Summary line at FreeInstance counts the injected calls and every
 *                           <function> call made from the injection on (calls_after).
 *
 * Every line starts with "TRACE ", then key=value pairs, so the Python side parses them simply.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#ifndef MODEL_ID
#error "compile with -DMODEL_ID=\"fmu_plant\""
#endif

static void *real_lib;
static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static FILE *trace_file;
static long trace_max = 400;
static int env_read;
static char inject_fn[32];
static double inject_t = 1e300;
static int inject_status = -1;
static long inject_count = -1;

#define MAX_INST 64
static struct {
    fmi2Component c;
    char name[64];
    long lines;
    long dosteps;
    double t; /* end of the last accepted DoStep (start time before) */
    int injected;
    long injected_calls;
    long calls_after;
} inst[MAX_INST];

static void read_env(void) {
    if (env_read) return;
    env_read = 1;
    if (trace_file) fclose(trace_file);
    trace_file = NULL;
    inject_fn[0] = 0;
    inject_t = 1e300;
    inject_status = -1;
    inject_count = -1;
    const char *p = getenv("FMU_TRACE");
    if (p && *p) trace_file = fopen(p, "a");
    const char *m = getenv("FMU_TRACE_MAX");
    if (m) trace_max = atol(m);
    const char *inj = getenv("FMU_INJECT");
    if (inj) {
        char id[64], fn[32];
        double t;
        int st;
        long count = -1;
        if (sscanf(inj, "%63[^:]:%31[^:]:%lf:%d:%ld", id, fn, &t, &st, &count) >= 4 && strcmp(id, MODEL_ID) == 0) {
            strcpy(inject_fn, fn);
            inject_t = t;
            inject_status = st;
            inject_count = count;
        }
    }
}

static int slot_of(fmi2Component c) {
    for (int i = 0; i < MAX_INST; i++)
        if (inst[i].c == c && c) return i;
    return -1;
}

static void trace(fmi2Component c, const char *fmt, ...) {
    read_env();
    if (!trace_file) return;
    pthread_mutex_lock(&lock);
    int s = slot_of(c);
    if (s < 0 || inst[s].lines < trace_max) {
        if (s >= 0) inst[s].lines++;
        fprintf(trace_file, "TRACE model=%s inst=%s ", MODEL_ID, s >= 0 ? inst[s].name : "?");
        va_list ap;
        va_start(ap, fmt);
        vfprintf(trace_file, fmt, ap);
        va_end(ap);
        fputc('\n', trace_file);
        fflush(trace_file);
    }
    pthread_mutex_unlock(&lock);
}

static void *sym(const char *name) {
    if (!real_lib) {
        Dl_info info;
        char path[4096];
        if (!dladdr((void *)&sym, &info) || !info.dli_fname) return NULL;
        snprintf(path, sizeof path, "%s", info.dli_fname);
        char *slash = strrchr(path, '/');
        snprintf(slash ? slash + 1 : path, sizeof path - (slash ? (size_t)(slash + 1 - path) : 0),
                 "%s.traced.so", MODEL_ID);
        real_lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
        if (!real_lib) {
            fprintf(stderr, "fmu_tracer: cannot load %s: %s\n", path, dlerror());
            return NULL;
        }
    }
    return dlsym(real_lib, name);
}

#define REAL(name) ((name##TYPE *)sym(#name))

static int injecting(fmi2Component c, const char *fn, double t) {
    read_env();
    if (inject_status < 0 || strcmp(fn, inject_fn) != 0) return 0;
    int s = slot_of(c);
    if (s < 0) return 0;
    if (!inst[s].injected && t >= inject_t - 1e-12) inst[s].injected = 1;
    if (!inst[s].injected) return 0;
    inst[s].calls_after++;
    if (inject_count >= 0 && inst[s].injected_calls >= inject_count) return 0;
    inst[s].injected_calls++;
    return 1;
}

static void vals(char *buf, size_t n, const fmi2ValueReference vr[], size_t nvr, const fmi2Real v[]) {
    size_t used = 0;
    buf[0] = 0;
    for (size_t i = 0; i < nvr && i < 12 && used + 40 < n; i++)
        used += (size_t)snprintf(buf + used, n - used, "%s%u=%.17g", i ? "," : "", vr[i], v ? v[i] : 0.0);
    if (nvr > 12 && used + 8 < n) snprintf(buf + used, n - used, ",...");
}

/* ------------------------------------------------------------------------------------------- */

const char *fmi2GetTypesPlatform(void) { return REAL(fmi2GetTypesPlatform)(); }
const char *fmi2GetVersion(void) { return REAL(fmi2GetVersion)(); }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *f, fmi2Boolean vis, fmi2Boolean log) {
    pthread_mutex_lock(&lock);
    env_read = 0;
    read_env();
    pthread_mutex_unlock(&lock);
    fmi2Component c = REAL(fmi2Instantiate)(name, type, guid, res, f, vis, log);
    pthread_mutex_lock(&lock);
    for (int i = 0; i < MAX_INST && c; i++)
        if (!inst[i].c) {
            memset(&inst[i], 0, sizeof inst[i]);
            inst[i].c = c;
            snprintf(inst[i].name, sizeof inst[i].name, "%s", name ? name : "(null)");
            break;
        }
    pthread_mutex_unlock(&lock);
    trace(c, "fn=Instantiate type=%d loggingOn=%d ok=%d resource=%s", (int)type, (int)log, c != NULL,
          res ? res : "(null)");
    return c;
}

void fmi2FreeInstance(fmi2Component c) {
    int s = slot_of(c);
    trace(c, "fn=FreeInstance dosteps=%ld t=%.17g injected_calls=%ld", s >= 0 ? inst[s].dosteps : -1,
          s >= 0 ? inst[s].t : 0.0, s >= 0 ? inst[s].injected_calls : 0);
    /* the summary line is always written, whatever FMU_TRACE_MAX says */
    if (trace_file && s >= 0) {
        pthread_mutex_lock(&lock);
        fprintf(trace_file, "TRACE model=%s inst=%s fn=Summary dosteps=%ld t=%.17g injected_calls=%ld calls_after=%ld\n",
                MODEL_ID, inst[s].name, inst[s].dosteps, inst[s].t, inst[s].injected_calls, inst[s].calls_after);
        fflush(trace_file);
        inst[s].c = NULL;
        pthread_mutex_unlock(&lock);
    }
    REAL(fmi2FreeInstance)(c);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    fmi2Status st = REAL(fmi2SetDebugLogging)(c, on, n, cats);
    trace(c, "fn=SetDebugLogging on=%d n=%zu status=%d", (int)on, n, (int)st);
    return st;
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stopDef, fmi2Real stop) {
    fmi2Status st = REAL(fmi2SetupExperiment)(c, tolDef, tol, start, stopDef, stop);
    int s = slot_of(c);
    if (s >= 0) inst[s].t = start;
    trace(c, "fn=SetupExperiment toleranceDefined=%d tolerance=%.17g startTime=%.17g stopTimeDefined=%d stopTime=%.17g status=%d",
          (int)tolDef, tol, start, (int)stopDef, stop, (int)st);
    return st;
}

#define SIMPLE(NAME, LABEL)                                   \
    fmi2Status NAME(fmi2Component c) {                        \
        fmi2Status st = REAL(NAME)(c);                        \
        trace(c, "fn=" LABEL " status=%d", (int)st);          \
        return st;                                            \
    }
SIMPLE(fmi2EnterInitializationMode, "EnterInitializationMode")
SIMPLE(fmi2ExitInitializationMode, "ExitInitializationMode")
SIMPLE(fmi2Terminate, "Terminate")
SIMPLE(fmi2Reset, "Reset")
SIMPLE(fmi2CancelStep, "CancelStep")

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    int s = slot_of(c);
    if (injecting(c, "GetReal", s >= 0 ? inst[s].t : 0.0)) return (fmi2Status)inject_status;
    fmi2Status st = REAL(fmi2GetReal)(c, vr, n, v);
    char buf[640];
    vals(buf, sizeof buf, vr, n, v);
    trace(c, "fn=GetReal t=%.17g n=%zu vals=%s status=%d", s >= 0 ? inst[s].t : 0.0, n, buf, (int)st);
    return st;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    int s = slot_of(c);
    if (injecting(c, "SetReal", s >= 0 ? inst[s].t : 0.0)) return (fmi2Status)inject_status;
    fmi2Status st = REAL(fmi2SetReal)(c, vr, n, v);
    char buf[640];
    vals(buf, sizeof buf, vr, n, v);
    trace(c, "fn=SetReal t=%.17g n=%zu vals=%s status=%d", s >= 0 ? inst[s].t : 0.0, n, buf, (int)st);
    return st;
}

#define GETSET(NAME, LABEL, T)                                                                   \
    fmi2Status NAME(fmi2Component c, const fmi2ValueReference vr[], size_t n, T v[]) {           \
        fmi2Status st = REAL(NAME)(c, vr, n, v);                                                 \
        trace(c, "fn=" LABEL " n=%zu first_vr=%u status=%d", n, n ? vr[0] : 0u, (int)st);        \
        return st;                                                                               \
    }
GETSET(fmi2GetInteger, "GetInteger", fmi2Integer)
GETSET(fmi2GetBoolean, "GetBoolean", fmi2Boolean)
GETSET(fmi2GetString, "GetString", fmi2String)
GETSET(fmi2SetInteger, "SetInteger", const fmi2Integer)
GETSET(fmi2SetBoolean, "SetBoolean", const fmi2Boolean)
GETSET(fmi2SetString, "SetString", const fmi2String)

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
    fmi2Status st = REAL(fmi2GetFMUstate)(c, s);
    trace(c, "fn=GetFMUstate status=%d", (int)st);
    return st;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    fmi2Status st = REAL(fmi2SetFMUstate)(c, s);
    trace(c, "fn=SetFMUstate status=%d", (int)st);
    return st;
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) {
    fmi2Status st = REAL(fmi2FreeFMUstate)(c, s);
    trace(c, "fn=FreeFMUstate status=%d", (int)st);
    return st;
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    return REAL(fmi2SerializedFMUstateSize)(c, s, n);
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    return REAL(fmi2SerializeFMUstate)(c, s, b, n);
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    return REAL(fmi2DeSerializeFMUstate)(c, b, n, s);
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz, const fmi2Real du[],
                                        fmi2Real dz[]) {
    fmi2Status st = REAL(fmi2GetDirectionalDerivative)(c, u, nu, z, nz, du, dz);
    trace(c, "fn=GetDirectionalDerivative status=%d", (int)st);
    return st;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer o[], const fmi2Real v[]) {
    fmi2Status st = REAL(fmi2SetRealInputDerivatives)(c, vr, n, o, v);
    trace(c, "fn=SetRealInputDerivatives status=%d", (int)st);
    return st;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer o[], fmi2Real v[]) {
    fmi2Status st = REAL(fmi2GetRealOutputDerivatives)(c, vr, n, o, v);
    trace(c, "fn=GetRealOutputDerivatives status=%d", (int)st);
    return st;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    int s = slot_of(c);
    if (injecting(c, "DoStep", t)) {
        trace(c, "fn=DoStep t=%.17g h=%.17g injected=%d", t, h, inject_status);
        return (fmi2Status)inject_status;
    }
    fmi2Status st = REAL(fmi2DoStep)(c, t, h, noSetPrior);
    if (s >= 0) {
        inst[s].dosteps++;
        if (st <= fmi2Warning) inst[s].t = t + h;
    }
    trace(c, "fn=DoStep t=%.17g h=%.17g noSetFMUStatePriorToCurrentPoint=%d status=%d", t, h, (int)noSetPrior,
          (int)st);
    return st;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v) {
    fmi2Status st = REAL(fmi2GetStatus)(c, k, v);
    trace(c, "fn=GetStatus kind=%d status=%d", (int)k, (int)st);
    return st;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) {
    fmi2Status st = REAL(fmi2GetRealStatus)(c, k, v);
    trace(c, "fn=GetRealStatus kind=%d status=%d", (int)k, (int)st);
    return st;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v) {
    return REAL(fmi2GetIntegerStatus)(c, k, v);
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) {
    return REAL(fmi2GetBooleanStatus)(c, k, v);
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v) {
    return REAL(fmi2GetStringStatus)(c, k, v);
}
