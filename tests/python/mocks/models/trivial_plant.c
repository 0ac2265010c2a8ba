/* Trivial plant: per joint q' = U, exact for a held U (q(t + h) = q(t) + h U), qd = U, I = U/R.
 * The closed loop with the trivial controller then has a closed form (the driver's tests). */
#include "mock.h"

const size_t model_state_size = 0;

static void publish_rates(Mock *m) {
    for (int j = 0; j < 3; j++) {
        PJ(qd, j) = PJ(U, j);
        PJ(I, j) = PJ(U, j) / PJ(R, j);
    }
}

int model_initialize(Mock *m) {
    for (int j = 0; j < 3; j++) PJ(q, j) = PJ(q0, j);
    publish_rates(m);
    return 0;
}

int model_outputs(Mock *m) { (void)m; return 0; }

int model_step(Mock *m, double h) {
    for (int j = 0; j < 3; j++) PJ(q, j) += h * PJ(U, j);
    publish_rates(m);
    return 0;
}
