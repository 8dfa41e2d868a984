/* Error paths of the C API: NULL pointers, buffer lengths, values the core rejects (NaN, a
 * duration <= 0, an infeasible duration, ill-posed conditions), the per-thread last error
 * (status, argument, requirement, value, message) and NULL handles on failure.
 * Exit status 0 when every check holds. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "reachplan.h"

static int failures = 0;

#define CHECK(condition)                                                          \
    do {                                                                          \
        if (!(condition)) {                                                       \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #condition); \
            failures++;                                                           \
        }                                                                         \
    } while (0)

/* `status` is `expected`, the last error says so and names `argument`; the message contains
 * `fragment`. */
static void expect_error(int line, reachplan_status status, reachplan_status expected, const char *argument,
                         const char *fragment) {
    const char *message = reachplan_last_error_message();
    if (status != expected || reachplan_last_error_status() != expected ||
        strcmp(reachplan_last_error_argument(), argument) != 0 || strstr(message, fragment) == NULL ||
        strncmp(message, argument, strlen(argument)) != 0) {
        fprintf(stderr, "line %d: got %s (argument \"%s\", message \"%s\"), expected %s naming \"%s\" with \"%s\"\n", line,
                reachplan_status_name(status), reachplan_last_error_argument(), message, reachplan_status_name(expected),
                argument, fragment);
        failures++;
    }
}

#define EXPECT_ERROR(call, status, argument, fragment) expect_error(__LINE__, (call), (status), (argument), (fragment))

/* A non-NULL pointer value that a failing planner must overwrite with NULL. */
static reachplan_trajectory *sentinel(void) {
    static char byte;
    return (reachplan_trajectory *)(void *)&byte;
}

static void planning_errors(void) {
    const double start = 0.0, end = 0.3, nan = NAN;
    reachplan_trajectory *trajectory = sentinel();

    /* Before any failure on this thread there is no last error. */
    CHECK(reachplan_last_error_status() == REACHPLAN_OK);
    CHECK(strcmp(reachplan_last_error_message(), "") == 0);

    /* NULL pointers: the interface's own checks. */
    EXPECT_ERROR(reachplan_minimum_effort(1, &start, &end, 0.5, NULL, NULL), REACHPLAN_NULL_POINTER, "trajectory", "non-null");
    EXPECT_ERROR(reachplan_minimum_effort(1, NULL, &end, 0.5, NULL, &trajectory), REACHPLAN_NULL_POINTER, "start", "got NULL");
    CHECK(trajectory == NULL);
    EXPECT_ERROR(reachplan_beta_profile(1, &start, NULL, 0.5, 3.0, 3.0, NULL, &trajectory), REACHPLAN_NULL_POINTER, "end", "NULL");
    EXPECT_ERROR(reachplan_bounded_effort(1, &start, &end, 1.0, NULL, NULL, &trajectory), REACHPLAN_NULL_POINTER, "max_control", "NULL");
    {
        reachplan_minimum_effort_options options = reachplan_minimum_effort_options_default();
        options.initial_count = 2;
        EXPECT_ERROR(reachplan_minimum_effort(1, &start, &end, 0.5, &options, &trajectory), REACHPLAN_NULL_POINTER,
                     "initial_entries", "NULL");
    }
    {
        reachplan_boundary_entry entry = {REACHPLAN_FIXED, NULL, 0.0};
        reachplan_minimum_effort_options options = reachplan_minimum_effort_options_default();
        options.final_entries = &entry;
        options.final_count = 1;
        EXPECT_ERROR(reachplan_minimum_effort(1, &start, &end, 0.5, &options, &trajectory), REACHPLAN_NULL_POINTER,
                     "final[0].value", "NULL");
        entry.condition = 7; /* not a reachplan_condition */
        EXPECT_ERROR(reachplan_minimum_effort(1, &start, &end, 0.5, &options, &trajectory), REACHPLAN_INVALID_ARGUMENT,
                     "final[0].condition", "got 7");
    }
    /* Re-planning into a handle: NULL is refused; a failure leaves the handle's movement. */
    EXPECT_ERROR(reachplan_minimum_effort_into(1, &start, &end, 0.5, NULL, NULL), REACHPLAN_NULL_POINTER, "trajectory", "non-null");
    EXPECT_ERROR(reachplan_minimum_time_into(1, &start, &end, NULL, NULL), REACHPLAN_NULL_POINTER, "trajectory", "non-null");
    {
        reachplan_trajectory *kept = NULL;
        double duration = 0.0, value = 0.0;
        const double bound = 40.0;
        reachplan_minimum_time_options options = reachplan_minimum_time_options_default();
        CHECK(reachplan_minimum_effort(1, &start, &end, 0.5, NULL, &kept) == REACHPLAN_OK);
        EXPECT_ERROR(reachplan_minimum_effort_into(1, &start, &end, -1.0, NULL, kept), REACHPLAN_INVALID_ARGUMENT, "duration", "got -1");
        EXPECT_ERROR(reachplan_minimum_effort_into(1, &nan, &end, 0.5, NULL, kept), REACHPLAN_INVALID_ARGUMENT, "start", "nan");
        EXPECT_ERROR(reachplan_minimum_time_into(1, &start, &end, &options, kept), REACHPLAN_INVALID_ARGUMENT, "max_control", "");
        options.max_control = &bound;
        EXPECT_ERROR(reachplan_minimum_time_into(1, &start, &start, &options, kept), REACHPLAN_INVALID_ARGUMENT, "end", "");
        CHECK(reachplan_trajectory_duration(kept, &duration) == REACHPLAN_OK && duration == 0.5);
        CHECK(reachplan_trajectory_evaluate_at(kept, 0.25, 0, &value, 1) == REACHPLAN_OK && fabs(value - 0.15) < 1e-15);
        /* A successful re-plan replaces the movement and its switch times. */
        CHECK(reachplan_minimum_time_into(1, &start, &end, &options, kept) == REACHPLAN_OK);
        CHECK(reachplan_trajectory_duration(kept, &duration) == REACHPLAN_OK && duration != 0.5);
        {
            double times[8];
            size_t length = 0;
            CHECK(reachplan_trajectory_switch_times(kept, 0, times, 8, &length) == REACHPLAN_OK && length == 4);
        }
        reachplan_trajectory_free(kept);
    }
    EXPECT_ERROR(reachplan_superpose(NULL, 2, &trajectory), REACHPLAN_NULL_POINTER, "parts", "NULL");
    {
        const reachplan_trajectory *parts[2] = {NULL, NULL};
        EXPECT_ERROR(reachplan_superpose(parts, 2, &trajectory), REACHPLAN_NULL_POINTER, "parts[0]", "NULL");
    }

    /* Values: the core's checks, passed through with its argument names and messages. */
    trajectory = sentinel();
    EXPECT_ERROR(reachplan_minimum_effort(1, &nan, &end, 0.5, NULL, &trajectory), REACHPLAN_INVALID_ARGUMENT, "start", "nan");
    CHECK(trajectory == NULL);
    CHECK(strcmp(reachplan_last_error_requirement(), "finite") == 0);
    CHECK(strcmp(reachplan_last_error_value(), "nan") == 0);
    EXPECT_ERROR(reachplan_minimum_effort(1, &start, &end, 0.0, NULL, &trajectory), REACHPLAN_INVALID_ARGUMENT, "duration",
                 "positive and finite, got 0");
    EXPECT_ERROR(reachplan_minimum_effort(1, &start, &end, -1.0, NULL, &trajectory), REACHPLAN_INVALID_ARGUMENT, "duration",
                 "got -1");
    EXPECT_ERROR(reachplan_minimum_effort(1, &start, &end, NAN, NULL, &trajectory), REACHPLAN_INVALID_ARGUMENT, "duration",
                 "got nan");
    EXPECT_ERROR(reachplan_minimum_effort(0, &start, &end, 0.5, NULL, &trajectory), REACHPLAN_INVALID_ARGUMENT, "start",
                 "empty");
    {
        reachplan_minimum_effort_options options = reachplan_minimum_effort_options_default();
        options.order = 0.5;
        EXPECT_ERROR(reachplan_minimum_effort(1, &start, &end, 0.5, &options, &trajectory), REACHPLAN_INVALID_ARGUMENT, "order",
                     "0.5");
        /* Both positions natural: no unique optimum. */
        options = reachplan_minimum_effort_options_default();
        options.start_condition = REACHPLAN_NATURAL;
        options.end_condition = REACHPLAN_NATURAL;
        CHECK(reachplan_minimum_effort(1, &start, &end, 0.5, &options, &trajectory) == REACHPLAN_ILL_POSED);
        CHECK(reachplan_last_error_status() == REACHPLAN_ILL_POSED && trajectory == NULL);
    }
    {
        /* A duration below the minimum time (0.6214 s for this bound) is infeasible. */
        const double bound = 40.0;
        EXPECT_ERROR(reachplan_bounded_effort(1, &start, &end, 0.5, &bound, NULL, &trajectory), REACHPLAN_INFEASIBLE, "duration",
                     "0.5");
        CHECK(trajectory == NULL);
    }
    {
        reachplan_minimum_time_options options = reachplan_minimum_time_options_default();
        const double bound = 40.0, duration = 0.6;
        EXPECT_ERROR(reachplan_minimum_time(1, &start, &end, &options, &trajectory), REACHPLAN_INVALID_ARGUMENT, "max_control",
                     "neither");
        options.max_control = &bound;
        options.duration = &duration;
        EXPECT_ERROR(reachplan_minimum_time(1, &start, &end, &options, &trajectory), REACHPLAN_INVALID_ARGUMENT, "max_control",
                     "both");
        options.duration = NULL;
        EXPECT_ERROR(reachplan_minimum_time(1, &start, &start, &options, &trajectory), REACHPLAN_INVALID_ARGUMENT, "end", "");
    }
    {
        reachplan_minimum_effort_options options = reachplan_minimum_effort_options_default();
        const double via = 0.1, late = 0.7;
        options.via = &via;
        options.via_count = 1;
        options.via_times = &late;
        EXPECT_ERROR(reachplan_minimum_effort(1, &start, &end, 0.5, &options, &trajectory), REACHPLAN_INVALID_ARGUMENT,
                     "via_times[0]", "strictly inside");
    }
    CHECK(strcmp(reachplan_status_name(REACHPLAN_INFEASIBLE), "REACHPLAN_INFEASIBLE") == 0);
    CHECK(strcmp(reachplan_status_name(1000), "unknown status") == 0);
    CHECK(strlen(reachplan_version()) >= 5);
}

static void trajectory_errors(void) {
    const double start = 0.0, end = 0.3;
    double value = 0.0, values[4], times[2] = {0.1, 0.2};
    size_t dims = 0, length = 99;
    reachplan_trajectory *trajectory = NULL, *timed = NULL;
    reachplan_minimum_time_options options = reachplan_minimum_time_options_default();
    const double bound = 40.0;
    options.max_control = &bound;
    CHECK(reachplan_minimum_effort(1, &start, &end, 0.5, NULL, &trajectory) == REACHPLAN_OK && trajectory != NULL);
    CHECK(reachplan_minimum_time(1, &start, &end, &options, &timed) == REACHPLAN_OK && timed != NULL);

    /* A success leaves the last error as it was. */
    reachplan_trajectory_free(NULL);
    EXPECT_ERROR(reachplan_trajectory_duration(NULL, &value), REACHPLAN_NULL_POINTER, "trajectory", "NULL");
    CHECK(reachplan_trajectory_duration(trajectory, &value) == REACHPLAN_OK && value == 0.5);
    CHECK(reachplan_last_error_status() == REACHPLAN_NULL_POINTER);

    EXPECT_ERROR(reachplan_trajectory_dims(trajectory, NULL), REACHPLAN_NULL_POINTER, "dims", "NULL");
    EXPECT_ERROR(reachplan_trajectory_cost(NULL, &value), REACHPLAN_NULL_POINTER, "trajectory", "NULL");
    EXPECT_ERROR(reachplan_trajectory_start_time(trajectory, NULL), REACHPLAN_NULL_POINTER, "start_time", "NULL");
    EXPECT_ERROR(reachplan_trajectory_end_time(trajectory, NULL), REACHPLAN_NULL_POINTER, "end_time", "NULL");
    CHECK(reachplan_trajectory_dims(trajectory, &dims) == REACHPLAN_OK && dims == 1);

    /* Buffer lengths. */
    EXPECT_ERROR(reachplan_trajectory_evaluate_at(trajectory, 0.1, 0, values, 2), REACHPLAN_BAD_LENGTH, "out_length", "(1), got 2");
    EXPECT_ERROR(reachplan_trajectory_evaluate_at(trajectory, 0.1, 0, NULL, 1), REACHPLAN_NULL_POINTER, "out", "NULL");
    EXPECT_ERROR(reachplan_trajectory_evaluate(trajectory, times, 2, 0, values, 1), REACHPLAN_BAD_LENGTH, "out_length", "(2), got 1");
    EXPECT_ERROR(reachplan_trajectory_evaluate(trajectory, NULL, 2, 0, values, 2), REACHPLAN_NULL_POINTER, "times", "NULL");
    EXPECT_ERROR(reachplan_trajectory_evaluate(trajectory, times, 2, 0, NULL, 2), REACHPLAN_NULL_POINTER, "out", "NULL");
    EXPECT_ERROR(reachplan_trajectory_evaluate(trajectory, times, (size_t)-1 / 2 + 2, 0, values, 2), REACHPLAN_BAD_LENGTH,
                 "out_length", "");
    CHECK(reachplan_trajectory_evaluate(trajectory, NULL, 0, 0, NULL, 0) == REACHPLAN_OK);

    /* Copies: the length alone, a short buffer, an axis out of range. */
    CHECK(reachplan_trajectory_switch_times(timed, 0, NULL, 0, &length) == REACHPLAN_OK && length == 4);
    length = 0;
    EXPECT_ERROR(reachplan_trajectory_switch_times(timed, 0, values, 3, &length), REACHPLAN_BAD_LENGTH, "capacity", "(4), got 3");
    CHECK(length == 4);
    CHECK(reachplan_trajectory_switch_times(timed, 0, values, 4, &length) == REACHPLAN_OK && values[0] == 0.0);
    EXPECT_ERROR(reachplan_trajectory_switch_times(timed, 1, values, 4, &length), REACHPLAN_BAD_LENGTH, "axis", "below dims (1)");
    EXPECT_ERROR(reachplan_trajectory_switch_times(timed, 0, values, 4, NULL), REACHPLAN_NULL_POINTER, "length", "NULL");
    EXPECT_ERROR(reachplan_trajectory_switch_times(timed, 0, NULL, 4, &length), REACHPLAN_NULL_POINTER, "out", "NULL");
    CHECK(reachplan_trajectory_switch_times(trajectory, 0, values, 4, &length) == REACHPLAN_OK && length == 0);
    CHECK(reachplan_trajectory_via_times(trajectory, NULL, 0, &length) == REACHPLAN_OK && length == 0);

    /* Values the core handles: NaN time gives NaN, outside the movement the end state holds. */
    CHECK(reachplan_trajectory_evaluate_at(trajectory, NAN, 0, values, 1) == REACHPLAN_OK && isnan(values[0]));
    CHECK(reachplan_trajectory_evaluate_at(trajectory, 9.0, 0, values, 1) == REACHPLAN_OK && values[0] == 0.3);
    CHECK(reachplan_trajectory_evaluate_at(trajectory, 9.0, 1, values, 1) == REACHPLAN_OK && values[0] == 0.0);

    /* Evaluation in place: the output may overlap the times. */
    {
        double buffer[2] = {0.25, 0.5};
        CHECK(reachplan_trajectory_evaluate(trajectory, buffer, 2, 0, buffer, 2) == REACHPLAN_OK);
        CHECK(fabs(buffer[0] - 0.15) < 1e-15 && buffer[1] == 0.3);
    }
    /* A superposition of handles of different dims is the core's error. */
    {
        const double start3[3] = {0, 0, 0}, end3[3] = {1, 1, 1};
        reachplan_trajectory *three = NULL, *sum = sentinel();
        const reachplan_trajectory *parts[2];
        CHECK(reachplan_minimum_effort(3, start3, end3, 1.0, NULL, &three) == REACHPLAN_OK);
        parts[0] = trajectory;
        parts[1] = three;
        EXPECT_ERROR(reachplan_superpose(parts, 2, &sum), REACHPLAN_INVALID_ARGUMENT, "trajectories[1]", "axes");
        CHECK(sum == NULL);
        reachplan_trajectory_free(three);
    }
    reachplan_trajectory_free(trajectory);
    reachplan_trajectory_free(timed);
}

int main(void) {
    planning_errors();
    trajectory_errors();
    if (failures != 0) {
        fprintf(stderr, "%d checks failed\n", failures);
        return 1;
    }
    printf("error paths: all checks hold\n");
    return 0;
}
