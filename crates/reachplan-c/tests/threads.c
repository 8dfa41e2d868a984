/* Thread safety of the C API: threads plan and evaluate concurrently (each its own movements,
 * and all of them one shared handle), and each thread reads its own last error while the others
 * fail differently. Every result must equal what the main thread computes alone.
 * Exit status 0 when every check holds. */
/* pthread barriers are POSIX.1-2001 (not plain C11). */
#define _POSIX_C_SOURCE 200112L
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "reachplan.h"

#define THREADS 4
#define ROUNDS 3000
#define SAMPLES 64

static const reachplan_trajectory *shared;
static double shared_expected[4][SAMPLES * 3];
static double times[SAMPLES];
static pthread_barrier_t barrier;

typedef struct {
    int index;
    int failures;
} worker;

/* Plan the movement of thread `index`, round `round` (a different order and duration each). */
static reachplan_status plan(int index, int round, reachplan_trajectory **trajectory) {
    reachplan_minimum_effort_options options = reachplan_minimum_effort_options_default();
    const double start = 0.01 * index, end = 0.3 + 0.001 * round;
    options.order = 2 + (index + round) % 5;
    return reachplan_minimum_effort(1, &start, &end, 0.4 + 0.01 * index, &options, trajectory);
}

/* The positions of one plan at `times`. */
static int positions(int index, int round, double *out) {
    reachplan_trajectory *trajectory = NULL;
    int ok = plan(index, round, &trajectory) == REACHPLAN_OK &&
             reachplan_trajectory_evaluate(trajectory, times, SAMPLES, 0, out, SAMPLES) == REACHPLAN_OK;
    reachplan_trajectory_free(trajectory);
    return ok;
}

static void *run(void *argument) {
    worker *self = argument;
    double got[SAMPLES], expected[SAMPLES], shared_got[SAMPLES * 3];
    char message[256];
    int round;
    const double start = 0.0, end = 0.3;
    reachplan_trajectory *none = NULL;
    pthread_barrier_wait(&barrier);
    for (round = 0; round < ROUNDS; round++) {
        /* Its own plans. */
        double value;
        reachplan_trajectory *trajectory = NULL;
        if (plan(self->index, round, &trajectory) != REACHPLAN_OK ||
            reachplan_trajectory_evaluate(trajectory, times, SAMPLES, 0, got, SAMPLES) != REACHPLAN_OK ||
            reachplan_trajectory_evaluate_at(trajectory, times[round % SAMPLES], 0, &value, 1) != REACHPLAN_OK ||
            value != got[round % SAMPLES]) {
            self->failures++;
        }
        reachplan_trajectory_free(trajectory);
        /* The shared handle, read by every thread at once. */
        if (reachplan_trajectory_evaluate(shared, times, SAMPLES, (size_t)(round % 4), shared_got, SAMPLES * 3) != REACHPLAN_OK ||
            memcmp(shared_got, shared_expected[round % 4], sizeof shared_got) != 0) {
            self->failures++;
        }
    }
    /* Each thread fails with its own duration; the others' failures do not touch its error. */
    snprintf(message, sizeof message, "duration must be positive and finite, got %d.0", -(self->index + 1));
    if (reachplan_minimum_effort(1, &start, &end, -(self->index + 1), NULL, &none) != REACHPLAN_INVALID_ARGUMENT) {
        self->failures++;
    }
    pthread_barrier_wait(&barrier);
    if (strcmp(reachplan_last_error_message(), message) != 0 || strcmp(reachplan_last_error_argument(), "duration") != 0) {
        fprintf(stderr, "thread %d reads \"%s\"\n", self->index, reachplan_last_error_message());
        self->failures++;
    }
    /* The results equal the main thread's. */
    for (round = 0; round < ROUNDS; round += 37) {
        if (!positions(self->index, round, got) || !positions(self->index, round, expected) ||
            memcmp(got, expected, sizeof got) != 0) {
            self->failures++;
        }
    }
    return NULL;
}

int main(void) {
    pthread_t threads[THREADS];
    worker workers[THREADS];
    reachplan_trajectory *trajectory = NULL;
    reachplan_minimum_time_options options = reachplan_minimum_time_options_default();
    const double start[3] = {0.0, 0.1, 0.2}, end[3] = {0.3, -0.1, 0.25}, bound[3] = {40.0, 40.0, 40.0};
    double first[SAMPLES], expected_positions[THREADS][SAMPLES];
    int failures = 0, i;
    for (i = 0; i < SAMPLES; i++) {
        times[i] = -0.05 + 0.8 * i / (SAMPLES - 1);
    }
    /* The shared handle: a 3-D minimum-time movement, derivatives 0..3 read by every thread. */
    options.max_control = bound;
    if (reachplan_minimum_time(3, start, end, &options, &trajectory) != REACHPLAN_OK) {
        fprintf(stderr, "planning the shared movement failed: %s\n", reachplan_last_error_message());
        return 1;
    }
    for (i = 0; i < 4; i++) {
        if (reachplan_trajectory_evaluate(trajectory, times, SAMPLES, (size_t)i, shared_expected[i], SAMPLES * 3) != REACHPLAN_OK) {
            return 1;
        }
    }
    shared = trajectory;
    for (i = 0; i < THREADS; i++) {
        if (!positions(i, 0, expected_positions[i])) {
            return 1;
        }
    }
    pthread_barrier_init(&barrier, NULL, THREADS);
    for (i = 0; i < THREADS; i++) {
        workers[i].index = i;
        workers[i].failures = 0;
        pthread_create(&threads[i], NULL, run, &workers[i]);
    }
    for (i = 0; i < THREADS; i++) {
        pthread_join(threads[i], NULL);
        failures += workers[i].failures;
    }
    pthread_barrier_destroy(&barrier);
    /* The main thread's results after the threads ran are the same as before. */
    for (i = 0; i < THREADS; i++) {
        if (!positions(i, 0, first) || memcmp(first, expected_positions[i], sizeof first) != 0) {
            failures++;
        }
    }
    /* The main thread never failed: its last error is still none. */
    if (reachplan_last_error_status() != REACHPLAN_OK) {
        failures++;
    }
    reachplan_trajectory_free(trajectory);
    if (failures != 0) {
        fprintf(stderr, "%d failures across %d threads\n", failures, THREADS);
        return 1;
    }
    printf("%d threads x %d rounds: every result equals the single-threaded one\n", THREADS, ROUNDS);
    return 0;
}
