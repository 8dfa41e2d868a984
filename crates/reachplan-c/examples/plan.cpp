// Plan movements through the C++ wrapper (include/reachplan.hpp): RAII handles, exceptions
// carrying the rejected argument.
//
//   c++ -std=c++17 plan.cpp -lreachplan -o plan_cpp && ./plan_cpp   (or the CMake project in tests/)
#include <cmath>
#include <cstdio>
#include <vector>

#include "reachplan.hpp"

int main() {
    // A minimum-snap reach in 3-D, sampled at five times (row-major: time, then axis).
    reachplan_minimum_effort_options options = reachplan_minimum_effort_options_default();
    options.order = 4.0;
    const reachplan::trajectory snap = reachplan::minimum_effort({0.0, 0.0, 0.0}, {0.1, 0.2, 0.3}, 0.8, options);
    const std::vector<double> times = {0.0, 0.2, 0.4, 0.6, 0.8};
    const std::vector<double> positions = snap.evaluate(times);
    std::printf("minimum snap over %.1f s, cost %.6g\n", snap.duration(), snap.cost());
    for (std::size_t k = 0; k < times.size(); ++k) {
        std::printf("  t = %.1f s  x = (%.6f, %.6f, %.6f) m\n", times[k], positions[3 * k], positions[3 * k + 1],
                    positions[3 * k + 2]);
    }

    // A reach through a via point at the optimal passage time.
    const double via[2] = {0.15, 0.1};
    reachplan_minimum_effort_options through = reachplan_minimum_effort_options_default();
    through.via = via;
    through.via_count = 1;
    const reachplan::trajectory curved = reachplan::minimum_effort({0.0, 0.0}, {0.3, 0.0}, 0.8, through);
    std::printf("via point passed at %.6f s; speed at 0.4 s: (%.6f, %.6f) m/s\n", curved.via_times().at(0),
                curved(0.4, 1).at(0), curved(0.4, 1).at(1));

    // Bounded effort and its arcs; a superposition of two handles.
    const reachplan::trajectory bounded = reachplan::bounded_effort({0.0}, {0.3}, 0.75, {40.0});
    std::printf("bounded effort arcs:");
    for (double t : bounded.switch_times()) {
        std::printf(" %.6f", t);
    }
    std::printf(" s\n");
    const reachplan::trajectory first = reachplan::minimum_effort({0.0}, {0.2}, 0.5);
    const reachplan::trajectory both = reachplan::superpose({&first, &bounded});
    std::printf("superposition ends at %.6f m\n", both(both.end_time()).at(0));

    // A control loop re-plans one handle every cycle, in place (no allocation): the target moves.
    reachplan::trajectory loop = reachplan::minimum_effort({0.0}, {0.3}, 0.5);
    for (int cycle = 1; cycle <= 3; ++cycle) {
        loop.replan_minimum_effort({0.0}, {0.3 + 0.01 * cycle}, 0.5);
    }
    std::printf("re-planned in place: ends at %.6f m\n", loop(loop.end_time()).at(0));
    if (std::fabs(loop(loop.end_time()).at(0) - 0.33) > 1e-15) {
        return 1;
    }
    loop.replan_minimum_time({0.0}, {0.3}, {40.0});
    std::printf("re-planned as minimum time: %zu switch times, %.6f s\n", loop.switch_times().size(), loop.duration());
    if (loop.switch_times().size() != 4) {
        return 1;
    }

    // Errors are exceptions naming the argument.
    try {
        reachplan::minimum_time({0.0}, {0.3}, {-1.0});
        return 1;
    } catch (const reachplan::error &e) {
        std::printf("%s on \"%s\": %s\n", reachplan_status_name(e.status()), e.argument().c_str(), e.what());
        if (e.status() != REACHPLAN_INVALID_ARGUMENT || e.argument() != "max_control") {
            return 1;
        }
    }
    try {
        reachplan::bounded_effort({0.0}, {0.3}, 0.5, {40.0});
        return 1;
    } catch (const reachplan::error &e) {
        std::printf("%s on \"%s\": %s\n", reachplan_status_name(e.status()), e.argument().c_str(), e.what());
        return e.status() == REACHPLAN_INFEASIBLE ? 0 : 1;
    }
}
