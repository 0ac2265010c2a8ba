/* Trivial controller: per joint U = -k1 (q - x_d) with x_d = 0, e1 = q, constant bounds
 * k_upper = a_u + a_o and k_lower = -(a_l + a_o); every other output stays 0. Like the real
 * controller it checks the bounds whenever it computes outputs from its inputs (GetReal of an
 * output, DoStep) and fails with fmi2Error and a message naming the joint and the time. */
#include "mock.h"

const size_t model_state_size = 0;

int model_initialize(Mock *m) { (void)m; return 0; }

int model_outputs(Mock *m) {
    for (int j = 0; j < 3; j++) {
        double q = PJ(q, j);
        double upper = PJ(a_u, j) + PJ(a_o, j), lower = -(PJ(a_l, j) + PJ(a_o, j));
        if (!(q < upper && q > lower)) {
            mock_error(m, "mock controller: joint %d left its bounds at t = %g s: q = %g, bounds [%g, %g]",
                       j + 1, m->t, q, lower, upper);
            return 1;
        }
        PJ(U, j) = -PJ(k1, j) * q;
        PJ(e1, j) = q;
        PJ(k_upper, j) = upper;
        PJ(k_lower, j) = lower;
    }
    return 0;
}

int model_step(Mock *m, double h) { (void)h; return model_outputs(m); }
