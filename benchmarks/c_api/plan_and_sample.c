/* Planning call plus one sample through the C API (reachplan.h), best of repeats.
 * The same loop and clock as plan_and_sample.rs (the core's Rust API); run.sh runs both and
 * prints the ratio. Two ways per case: a new handle per call (plan, sample, free), and
 * re-planning into one handle (the `_into` calls of a control loop, no allocation).
 * Prints one line per case and way: "<case> <best ns>" and "<case> <best ns> into". */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "reachplan.h"

#define REPEATS 5

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double sink = 0.0;

static const double start[3] = {0.0, 0.0, 0.0}, end[3] = {0.3, 0.2, 0.1}, bound[3] = {40.0, 40.0, 40.0};

/* The options of every call, made once (as a control loop makes them): the defaults, and the
 * bound of the minimum-time cases. */
static reachplan_minimum_effort_options effort_options;
static reachplan_minimum_time_options time_options;

/* Plan and sample one movement of case `which`, into `reused` when it is not NULL (else in a
 * new handle, released after the sample); 0 on success. */
static int plan_and_sample(int which, size_t i, reachplan_trajectory *reused) {
    double sample[3];
    size_t dims = which == 1 ? 3 : 1;
    double time = 0.1 + 1e-7 * (double)(i % 1000);
    reachplan_trajectory *trajectory = reused;
    reachplan_status status;
    if (which == 2) {
        status = reused ? reachplan_minimum_time_into(dims, start, end, &time_options, reused)
                        : reachplan_minimum_time(dims, start, end, &time_options, &trajectory);
    } else {
        status = reused ? reachplan_minimum_effort_into(dims, start, end, 0.5, &effort_options, reused)
                        : reachplan_minimum_effort(dims, start, end, 0.5, &effort_options, &trajectory);
    }
    if (status != REACHPLAN_OK || reachplan_trajectory_evaluate_at(trajectory, time, 0, sample, dims) != REACHPLAN_OK) {
        fprintf(stderr, "%s\n", reachplan_last_error_message());
        return 1;
    }
    sink += sample[0];
    if (!reused) {
        reachplan_trajectory_free(trajectory);
    }
    return 0;
}

/* Usage: plan_and_sample [CASE [ITERATIONS]]   (every case, 200000 iterations by default) */
int main(int argc, char **argv) {
    static const char *names[3] = {"minimum_jerk_1d", "minimum_jerk_3d", "minimum_time_order_3_1d"};
    const size_t iterations = argc > 2 ? (size_t)strtoul(argv[2], NULL, 10) : 200000;
    effort_options = reachplan_minimum_effort_options_default();
    time_options = reachplan_minimum_time_options_default();
    time_options.max_control = bound;
    for (int which = 0; which < 3; which++) {
        if (argc > 1 && strcmp(argv[1], names[which]) != 0) {
            continue;
        }
        /* The handle the `_into` calls re-plan (made by a first plan of the same case). */
        reachplan_trajectory *reused = NULL;
        const double origin[1] = {0.0}, target[1] = {1.0};
        if (reachplan_minimum_effort(1, origin, target, 1.0, NULL, &reused) != REACHPLAN_OK) {
            fprintf(stderr, "%s\n", reachplan_last_error_message());
            return 1;
        }
        for (int into = 0; into < 2; into++) {
            double best = 1e300;
            for (int repeat = 0; repeat < REPEATS; repeat++) {
                double begin = now();
                for (size_t i = 0; i < iterations; i++) {
                    if (plan_and_sample(which, i, into ? reused : NULL) != 0) {
                        return 1;
                    }
                }
                double elapsed = (now() - begin) / iterations;
                best = elapsed < best ? elapsed : best;
            }
            printf("%s %.2f%s\n", names[which], best * 1e9, into ? " into" : "");
        }
        reachplan_trajectory_free(reused);
    }
    return sink == 12345.0 ? 2 : 0; /* keeps the samples live */
}
