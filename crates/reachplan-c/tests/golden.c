/* The C API reproduces the Python package's numbers: every case of tests/reference/frontends.txt
 * (format and recipe: tests/reference/frontends.py) is planned through reachplan.h and its
 * duration, cost, switch or via times and samples x^(nu)(t), nu = 0..3, are compared to 1e-15
 * relative, with an absolute floor of 1e-15 times the largest magnitude of that quantity in the
 * case (for values near zero). Minimum-effort and minimum-time cases are planned twice: into a
 * new handle, and by the `_into` calls into an existing handle of another model and dimension
 * (whose movement, switch and via times they must replace).
 *
 * Usage: golden PATH/TO/frontends.txt    (exit status 0 when every case agrees) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reachplan.h"

#define TOLERANCE 1e-15
#define MAX_ARGUMENTS 32
#define MAX_NUMBERS 64
#define MAX_ENTRIES 8
#define MAX_TIMES 32
#define MAX_AXES 4
#define ORDERS_OF_DERIVATIVE 4

typedef struct {
    char key[64];
    char word[32]; /* karg: a word-valued argument */
    size_t count;
    double values[MAX_NUMBERS];
} argument;

typedef struct {
    char name[128];
    char model[64];
    argument arguments[MAX_ARGUMENTS];
    size_t argument_count;
    size_t dims;
    double duration;
    double cost;
    char list_key[32]; /* "" when the case has no list */
    size_t list_count;
    double list[MAX_NUMBERS];
    size_t time_count;
    double times[MAX_TIMES];
    size_t value_count[ORDERS_OF_DERIVATIVE];
    double values[ORDERS_OF_DERIVATIVE][MAX_TIMES * MAX_AXES];
} golden_case;

static int failures = 0;

static void fail(const char *name, const char *what) {
    fprintf(stderr, "FAIL %s: %s\n", name, what);
    failures++;
}

/* Read `count` doubles into `values` (at most `capacity`). */
static int read_numbers(FILE *file, size_t *count, double *values, size_t capacity) {
    if (fscanf(file, "%zu", count) != 1 || *count > capacity) {
        return 0;
    }
    for (size_t i = 0; i < *count; i++) {
        if (fscanf(file, "%lf", &values[i]) != 1) {
            return 0;
        }
    }
    return 1;
}

/* Read the next case; 0 at the end of the file, -1 on a malformed file. */
static int read_case(FILE *file, golden_case *c) {
    char token[128];
    memset(c, 0, sizeof *c);
    if (fscanf(file, "%127s", token) != 1) {
        return 0;
    }
    if (strcmp(token, "case") != 0 || fscanf(file, "%127s %63s", c->name, c->model) != 2) {
        return -1;
    }
    for (;;) {
        if (fscanf(file, "%127s", token) != 1) {
            return -1;
        }
        if (strcmp(token, "end") == 0) {
            return 1;
        }
        if (strcmp(token, "arg") == 0 || strcmp(token, "karg") == 0) {
            if (c->argument_count == MAX_ARGUMENTS) {
                return -1;
            }
            argument *a = &c->arguments[c->argument_count++];
            if (fscanf(file, "%63s", a->key) != 1) {
                return -1;
            }
            if (token[0] == 'k') {
                if (fscanf(file, "%31s", a->word) != 1) {
                    return -1;
                }
            } else if (!read_numbers(file, &a->count, a->values, MAX_NUMBERS)) {
                return -1;
            }
        } else if (strcmp(token, "dims") == 0) {
            if (fscanf(file, "%zu", &c->dims) != 1 || c->dims == 0 || c->dims > MAX_AXES) {
                return -1;
            }
        } else if (strcmp(token, "duration") == 0) {
            if (fscanf(file, "%lf", &c->duration) != 1) {
                return -1;
            }
        } else if (strcmp(token, "cost") == 0) {
            if (fscanf(file, "%lf", &c->cost) != 1) {
                return -1;
            }
        } else if (strcmp(token, "list") == 0) {
            if (fscanf(file, "%31s", c->list_key) != 1 || !read_numbers(file, &c->list_count, c->list, MAX_NUMBERS)) {
                return -1;
            }
        } else if (strcmp(token, "times") == 0) {
            if (!read_numbers(file, &c->time_count, c->times, MAX_TIMES)) {
                return -1;
            }
        } else if (strcmp(token, "values") == 0) {
            size_t nu;
            if (fscanf(file, "%zu", &nu) != 1 || nu >= ORDERS_OF_DERIVATIVE ||
                !read_numbers(file, &c->value_count[nu], c->values[nu], MAX_TIMES * MAX_AXES)) {
                return -1;
            }
        } else {
            return -1;
        }
    }
}

static const argument *find(const golden_case *c, const char *key) {
    for (size_t i = 0; i < c->argument_count; i++) {
        if (strcmp(c->arguments[i].key, key) == 0) {
            return &c->arguments[i];
        }
    }
    return NULL;
}

static double number(const golden_case *c, const char *key, double otherwise) {
    const argument *a = find(c, key);
    return a && a->count == 1 ? a->values[0] : otherwise;
}

/* A position argument as dims numbers (a single number is every axis's). */
static void position(const golden_case *c, const char *key, double *out) {
    const argument *a = find(c, key);
    for (size_t d = 0; d < c->dims; d++) {
        out[d] = a == NULL ? NAN : a->values[a->count == 1 ? 0 : d];
    }
}

/* The boundary entries of one side ("initial" or "final") into entries/targets. */
static size_t boundary_entries(const golden_case *c, const char *side, reachplan_boundary_entry *entries,
                               double targets[MAX_ENTRIES][MAX_AXES]) {
    size_t count = 0;
    for (size_t i = 0; i < MAX_ENTRIES; i++) {
        char key[64];
        const argument *a;
        reachplan_boundary_entry entry = {REACHPLAN_FIXED, targets[i], 0.0};
        snprintf(key, sizeof key, "%s_%zu", side, i);
        if ((a = find(c, key)) != NULL && a->word[0] != '\0') {
            if (strcmp(a->word, "natural") != 0) {
                return (size_t)-1;
            }
            entry.condition = REACHPLAN_NATURAL;
            entry.value = NULL;
        } else if (a != NULL) {
            for (size_t d = 0; d < c->dims; d++) {
                targets[i][d] = a->values[a->count == 1 ? 0 : d];
            }
        } else {
            snprintf(key, sizeof key, "%s_%zu_weighted", side, i);
            if ((a = find(c, key)) == NULL) {
                break;
            }
            entry.condition = REACHPLAN_NORMALIZED_WEIGHTED;
            for (size_t d = 0; d < c->dims; d++) {
                targets[i][d] = a->values[0];
            }
            entry.weight = a->values[1];
        }
        entries[count++] = entry;
    }
    return count;
}

/* Whether `plan` re-plans into an existing handle (the `_into` calls). */
static int into_existing = 0;

/* A handle of another model (minimum time, two axes, with switch times) for `_into` to re-plan;
 * NULL when planning it fails. */
static reachplan_trajectory *existing_handle(void) {
    static const double origin[2] = {0.0, 0.0}, target[2] = {1.0, -2.0}, bound[2] = {5.0, 5.0};
    reachplan_minimum_time_options options = reachplan_minimum_time_options_default();
    reachplan_trajectory *trajectory = NULL;
    options.max_control = bound;
    return reachplan_minimum_time(2, origin, target, &options, &trajectory) == REACHPLAN_OK ? trajectory : NULL;
}

static reachplan_status plan(const golden_case *c, reachplan_trajectory **trajectory) {
    double start[MAX_AXES], end[MAX_AXES];
    reachplan_trajectory *existing = NULL;
    if (into_existing && (existing = existing_handle()) == NULL) {
        return REACHPLAN_INTERNAL;
    }
    position(c, "start", start);
    if (strcmp(c->model, "minimum_effort") == 0) {
        reachplan_minimum_effort_options options = reachplan_minimum_effort_options_default();
        reachplan_boundary_entry initial[MAX_ENTRIES], final[MAX_ENTRIES];
        double initial_values[MAX_ENTRIES][MAX_AXES], final_values[MAX_ENTRIES][MAX_AXES];
        const argument *via = find(c, "via"), *via_times = find(c, "via_times");
        position(c, "end", end);
        options.order = number(c, "order", 3.0);
        options.start_time = number(c, "start_time", 0.0);
        options.initial_count = boundary_entries(c, "initial", initial, initial_values);
        options.final_count = boundary_entries(c, "final", final, final_values);
        if (options.initial_count == (size_t)-1 || options.final_count == (size_t)-1) {
            return REACHPLAN_INTERNAL;
        }
        options.initial_entries = initial;
        options.final_entries = final;
        if (via != NULL) {
            options.via = via->values;
            options.via_count = via->count / c->dims;
        }
        if (via_times != NULL) {
            options.via_times = via_times->values;
        }
        if (existing != NULL) {
            *trajectory = existing;
            return reachplan_minimum_effort_into(c->dims, start, end, number(c, "duration", NAN), &options, existing);
        }
        return reachplan_minimum_effort(c->dims, start, end, number(c, "duration", NAN), &options, trajectory);
    }
    if (strcmp(c->model, "beta_profile") == 0) {
        reachplan_beta_profile_options options = reachplan_beta_profile_options_default();
        position(c, "end", end);
        options.start_time = number(c, "start_time", 0.0);
        return reachplan_beta_profile(c->dims, start, end, number(c, "duration", NAN), number(c, "a", NAN),
                                      number(c, "b", NAN), &options, trajectory);
    }
    if (strcmp(c->model, "minimum_time") == 0) {
        reachplan_minimum_time_options options = reachplan_minimum_time_options_default();
        double bound[MAX_AXES];
        double duration = number(c, "duration", NAN);
        position(c, "end", end);
        options.order = number(c, "order", 3.0);
        options.start_time = number(c, "start_time", 0.0);
        if (find(c, "max_control") != NULL) {
            position(c, "max_control", bound);
            options.max_control = bound;
        }
        if (find(c, "duration") != NULL) {
            options.duration = &duration;
        }
        if (existing != NULL) {
            *trajectory = existing;
            return reachplan_minimum_time_into(c->dims, start, end, &options, existing);
        }
        return reachplan_minimum_time(c->dims, start, end, &options, trajectory);
    }
    reachplan_trajectory_free(existing);
    if (strcmp(c->model, "bounded_effort") == 0) {
        reachplan_bounded_effort_options options = reachplan_bounded_effort_options_default();
        double bound[MAX_AXES];
        position(c, "end", end);
        position(c, "max_control", bound);
        options.order = number(c, "order", 3.0);
        options.start_time = number(c, "start_time", 0.0);
        return reachplan_bounded_effort(c->dims, start, end, number(c, "duration", NAN), bound, &options, trajectory);
    }
    if (strcmp(c->model, "target_jump") == 0) {
        reachplan_target_jump_options options = reachplan_target_jump_options_default();
        double second[MAX_AXES];
        double second_duration = number(c, "second_duration", NAN);
        position(c, "first_target", end);
        position(c, "second_target", second);
        options.order = number(c, "order", 3.0);
        options.delay = number(c, "delay", 0.0);
        if (find(c, "second_duration") != NULL) {
            options.second_duration = &second_duration;
        }
        return reachplan_target_jump(c->dims, start, end, second, number(c, "duration", NAN),
                                     number(c, "jump_time", NAN), &options, trajectory);
    }
    return REACHPLAN_INTERNAL;
}

/* Whether `got` agrees with `want` to TOLERANCE relative, or absolute TOLERANCE * scale. */
static int agrees(double got, double want, double scale) {
    if (isnan(want)) {
        return isnan(got);
    }
    return fabs(got - want) <= TOLERANCE * fmax(fabs(want), scale);
}

static double largest_magnitude(const double *values, size_t count) {
    double largest = 0.0;
    for (size_t i = 0; i < count; i++) {
        largest = fmax(largest, fabs(values[i]));
    }
    return largest;
}

/* Compare `count` numbers; on a mismatch report the first with `what`. */
static void compare(const char *name, const char *what, const double *got, const double *want, size_t count) {
    double scale = largest_magnitude(want, count);
    for (size_t i = 0; i < count; i++) {
        if (!agrees(got[i], want[i], scale)) {
            char text[256];
            snprintf(text, sizeof text, "%s[%zu] = %.17g, expected %.17g", what, i, got[i], want[i]);
            fail(name, text);
            return;
        }
    }
}

static void check_case(const golden_case *c) {
    reachplan_trajectory *trajectory = NULL;
    size_t dims = 0, length = 0;
    double duration, cost, list[MAX_NUMBERS];
    double samples[MAX_TIMES * MAX_AXES], at[MAX_AXES];
    reachplan_status status = plan(c, &trajectory);
    if (status != REACHPLAN_OK) {
        char text[512];
        snprintf(text, sizeof text, "planning failed: %s: %s", reachplan_status_name(status), reachplan_last_error_message());
        fail(c->name, text);
        reachplan_trajectory_free(trajectory);
        return;
    }
    if (reachplan_trajectory_dims(trajectory, &dims) != REACHPLAN_OK || dims != c->dims) {
        fail(c->name, "dims");
    }
    if (reachplan_trajectory_duration(trajectory, &duration) != REACHPLAN_OK) {
        fail(c->name, "duration failed");
    }
    compare(c->name, "duration", &duration, &c->duration, 1);
    if (reachplan_trajectory_cost(trajectory, &cost) != REACHPLAN_OK) {
        fail(c->name, "cost failed");
    }
    compare(c->name, "cost", &cost, &c->cost, 1);
    if (strcmp(c->list_key, "switch_times") == 0) {
        status = reachplan_trajectory_switch_times(trajectory, 0, list, MAX_NUMBERS, &length);
    } else {
        status = reachplan_trajectory_via_times(trajectory, list, MAX_NUMBERS, &length);
    }
    if (status != REACHPLAN_OK || length != c->list_count) {
        fail(c->name, "number of switch or via times");
    } else {
        compare(c->name, c->list_key[0] ? c->list_key : "times", list, c->list, length);
    }
    for (size_t nu = 0; nu < ORDERS_OF_DERIVATIVE; nu++) {
        char what[64];
        size_t count = c->time_count * dims;
        if (c->value_count[nu] != count) {
            fail(c->name, "number of samples in the file");
            continue;
        }
        if (reachplan_trajectory_evaluate(trajectory, c->times, c->time_count, nu, samples, count) != REACHPLAN_OK) {
            fail(c->name, reachplan_last_error_message());
            continue;
        }
        snprintf(what, sizeof what, "x^(%zu) over the array", nu);
        compare(c->name, what, samples, c->values[nu], count);
        /* One time at a time gives the same numbers (scaled by the whole derivative's size). */
        for (size_t k = 0; k < c->time_count; k++) {
            double scale = largest_magnitude(c->values[nu], count);
            if (reachplan_trajectory_evaluate_at(trajectory, c->times[k], nu, at, dims) != REACHPLAN_OK) {
                fail(c->name, reachplan_last_error_message());
                break;
            }
            for (size_t d = 0; d < dims; d++) {
                if (!agrees(at[d], c->values[nu][k * dims + d], scale)) {
                    snprintf(what, sizeof what, "x^(%zu) at time %zu, axis %zu", nu, k, d);
                    fail(c->name, what);
                }
            }
        }
    }
    reachplan_trajectory_free(trajectory);
}

int main(int argc, char **argv) {
    static golden_case c;
    size_t cases = 0, replanned = 0;
    FILE *file;
    int read;
    if (argc != 2) {
        fprintf(stderr, "usage: %s PATH/TO/frontends.txt\n", argv[0]);
        return 2;
    }
    if ((file = fopen(argv[1], "r")) == NULL) {
        perror(argv[1]);
        return 2;
    }
    while ((read = read_case(file, &c)) == 1) {
        int before = failures;
        check_case(&c);
        printf("%s %s (%s)\n", failures == before ? "ok  " : "FAIL", c.name, c.model);
        if (strcmp(c.model, "minimum_effort") == 0 || strcmp(c.model, "minimum_time") == 0) {
            before = failures;
            into_existing = 1;
            check_case(&c);
            into_existing = 0;
            printf("%s %s (%s, into an existing handle)\n", failures == before ? "ok  " : "FAIL", c.name, c.model);
            replanned++;
        }
        cases++;
    }
    fclose(file);
    if (read < 0) {
        fprintf(stderr, "malformed reference file after %zu cases\n", cases);
        return 1;
    }
    if (cases < 18 || replanned < 10) {
        fprintf(stderr, "only %zu cases read (%zu re-planned into a handle)\n", cases, replanned);
        return 1;
    }
    printf("%zu cases (%zu also re-planned into a handle), %d failures\n", cases, replanned, failures);
    return failures == 0 ? 0 : 1;
}
