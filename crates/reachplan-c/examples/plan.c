/* Plan a minimum-jerk reach and a minimum-time movement through the C API and print samples.
 *
 *   cc -std=c11 plan.c -lreachplan -o plan && ./plan      (or the CMake project in tests/) */
#include <stdio.h>

#include "reachplan.h"

/* Print the failure of the last call and return 1. */
static int report(reachplan_status status) {
    fprintf(stderr, "%s (argument \"%s\"): %s\n", reachplan_status_name(status), reachplan_last_error_argument(),
            reachplan_last_error_message());
    return 1;
}

int main(void) {
    /* A 2-D minimum-jerk reach from (0, 0) to (0.3, 0.1) m in 0.5 s, starting at t = 1 s. */
    const double start[2] = {0.0, 0.0}, end[2] = {0.3, 0.1};
    reachplan_minimum_effort_options options = reachplan_minimum_effort_options_default();
    reachplan_trajectory *reach = NULL;
    reachplan_status status;
    double times[5], positions[5 * 2], velocity[2], cost;
    size_t k;
    options.order = 3.0;
    options.start_time = 1.0;
    if ((status = reachplan_minimum_effort(2, start, end, 0.5, &options, &reach)) != REACHPLAN_OK) {
        return report(status);
    }
    for (k = 0; k < 5; k++) {
        times[k] = 1.0 + 0.125 * (double)k;
    }
    /* Samples are row-major: positions[k * dims + d] is axis d at times[k]. */
    if ((status = reachplan_trajectory_evaluate(reach, times, 5, 0, positions, 5 * 2)) != REACHPLAN_OK ||
        (status = reachplan_trajectory_evaluate_at(reach, 1.25, 1, velocity, 2)) != REACHPLAN_OK ||
        (status = reachplan_trajectory_cost(reach, &cost)) != REACHPLAN_OK) {
        reachplan_trajectory_free(reach);
        return report(status);
    }
    printf("minimum jerk, cost %.6g m^2/s^5\n", cost);
    for (k = 0; k < 5; k++) {
        printf("  t = %.3f s  x = (%.6f, %.6f) m\n", times[k], positions[2 * k], positions[2 * k + 1]);
    }
    printf("  velocity at mid-movement (%.6f, %.6f) m/s\n", velocity[0], velocity[1]);
    reachplan_trajectory_free(reach);

    /* The minimum-time movement with |jerk| <= 40 m/s^3 and its switch times. */
    {
        const double from = 0.0, to = 0.3, max_jerk = 40.0;
        reachplan_minimum_time_options fastest = reachplan_minimum_time_options_default();
        reachplan_trajectory *movement = NULL;
        double switches[8];
        size_t count = 0;
        fastest.order = 3.0;
        fastest.max_control = &max_jerk;
        if ((status = reachplan_minimum_time(1, &from, &to, &fastest, &movement)) != REACHPLAN_OK) {
            return report(status);
        }
        status = reachplan_trajectory_switch_times(movement, 0, switches, 8, &count);
        if (status != REACHPLAN_OK) {
            reachplan_trajectory_free(movement);
            return report(status);
        }
        printf("minimum time with |jerk| <= 40 m/s^3: switch times");
        for (k = 0; k < count; k++) {
            printf(" %.6f", switches[k]);
        }
        printf(" s\n");
        reachplan_trajectory_free(movement);
    }

    /* A bad argument: the status says what kind, the last error what and why. */
    status = reachplan_minimum_effort(2, start, end, -0.5, NULL, &reach);
    printf("a negative duration: %s, argument \"%s\": %s\n", reachplan_status_name(status), reachplan_last_error_argument(),
           reachplan_last_error_message());
    return status == REACHPLAN_INVALID_ARGUMENT && reach == NULL ? 0 : 1;
}
