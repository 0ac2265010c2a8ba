/* The interface between the FMI 2.0 glue (fmi2_glue.c) and one mock model (models/<name>.c).
 *
 * Compiled with a generated "interface.h" (build.py, from the committed modelDescription.xml):
 * NR, NI, NB (sizes of the Real, Integer and Boolean value arrays, indexed by value reference),
 * GUID, START_VALUES(m) (every start value of the description), and VR_<name> for every
 * variable (the value reference of <name>, or of <name>[1]: the elements of an array have
 * consecutive value references, which build.py checks).
 */
#ifndef MOCK_H
#define MOCK_H

#include <stddef.h>
#include "fmi2Functions.h"
#include "interface.h"

typedef struct Mock {
    fmi2CallbackLogger log;
    fmi2ComponentEnvironment env;
    char name[64];
    double r[NR];
    int i[NI];
    int b[NB];
    double t, stop;
    int stop_defined;
    int failed; /* set by a model hook that failed: the instance is in the Error state */
    void *state; /* the model's own state, model_state_size bytes, zeroed at fmi2Instantiate */
} Mock;

/* The model's hooks. Each returns 0 on success; on failure it logs why (mock_error) first. */
extern const size_t model_state_size;
int model_initialize(Mock *m);         /* fmi2ExitInitializationMode: parameters are final */
int model_outputs(Mock *m);            /* fmi2GetReal: outputs from the inputs held at m->t */
int model_step(Mock *m, double h);     /* fmi2DoStep: advance from m->t to m->t + h */

/* Log an fmi2Error message (printf format) through the master's logger and mark the
 * instance failed. */
void mock_error(Mock *m, const char *format, ...);

#define P(name) (m->r[VR_##name])
#define PJ(name, j) (m->r[VR_##name + (j)])
#define BOOL(name) (m->b[VR_##name])
#define INT(name) (m->i[VR_##name])

#endif
