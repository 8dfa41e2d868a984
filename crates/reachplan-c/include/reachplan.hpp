// reachplan.hpp: a header-only C++17 wrapper of reachplan.h. A reachplan::trajectory owns its
// handle (moved, never copied; freed by its destructor); a failing call throws reachplan::error,
// which carries the status and the rejected argument. No logic beyond that: the C library checks
// every value. Thread safety as in C: a const trajectory may be used from several threads.
#ifndef REACHPLAN_HPP
#define REACHPLAN_HPP

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "reachplan.h"

namespace reachplan {

// A failed call: what() is the library's message ("duration must be positive and finite, got
// -1.0"), status() its kind and argument() the name of the rejected argument.
class error : public std::runtime_error {
public:
    error(reachplan_status status, std::string argument, const std::string &message)
        : std::runtime_error(message), status_(status), argument_(std::move(argument)) {}

    reachplan_status status() const noexcept { return status_; }
    const std::string &argument() const noexcept { return argument_; }

private:
    reachplan_status status_;
    std::string argument_;
};

// Throw the calling thread's last error if `status` is not REACHPLAN_OK.
inline void check(reachplan_status status) {
    if (status != REACHPLAN_OK) {
        throw error(status, reachplan_last_error_argument(), reachplan_last_error_message());
    }
}

namespace detail {
// `values` must hold `dims` numbers (the C functions read exactly that many).
inline void require_axes(const char *argument, const std::vector<double> &values, std::size_t dims) {
    if (values.size() != dims) {
        throw error(REACHPLAN_BAD_LENGTH, argument,
                    std::string(argument) + " must be one value per axis (" + std::to_string(dims) + "), got " +
                        std::to_string(values.size()) + " values");
    }
}

// The options of a minimum-time plan with |x^(n)| <= max_control (one value per axis of start and
// end, checked); `max_control` must outlive the call the options are passed to.
inline reachplan_minimum_time_options bounded_time_options(const std::vector<double> &start, const std::vector<double> &end,
                                                           const std::vector<double> &max_control, double order,
                                                           double start_time) {
    require_axes("end", end, start.size());
    require_axes("max_control", max_control, start.size());
    reachplan_minimum_time_options options = reachplan_minimum_time_options_default();
    options.order = order;
    options.start_time = start_time;
    options.max_control = max_control.data();
    return options;
}
}  // namespace detail

// A planned movement (immutable). Evaluate with traj(t, nu) or traj.evaluate(times, nu).
class trajectory {
public:
    // Take ownership of a handle made by the C API.
    explicit trajectory(reachplan_trajectory *handle) noexcept : handle_(handle) {}

    // The handle, for C functions (still owned by this object).
    const reachplan_trajectory *get() const noexcept { return handle_.get(); }

    std::size_t dims() const { return read<std::size_t>(reachplan_trajectory_dims); }
    double start_time() const { return read<double>(reachplan_trajectory_start_time); }
    double duration() const { return read<double>(reachplan_trajectory_duration); }
    double end_time() const { return read<double>(reachplan_trajectory_end_time); }
    // The criterion's value (NaN for a superposition or target jump).
    double cost() const { return read<double>(reachplan_trajectory_cost); }

    // The nu-th derivative of every axis at time t (dims values).
    std::vector<double> operator()(double t, std::size_t nu = 0) const {
        std::vector<double> out(dims());
        check(reachplan_trajectory_evaluate_at(get(), t, nu, out.data(), out.size()));
        return out;
    }

    // The nu-th derivative at every time, row-major (times.size() x dims).
    std::vector<double> evaluate(const std::vector<double> &times, std::size_t nu = 0) const {
        std::vector<double> out(times.size() * dims());
        check(reachplan_trajectory_evaluate(get(), times.data(), times.size(), nu, out.data(), out.size()));
        return out;
    }

    // Switch times of one axis (minimum time, bounded effort; empty for other models), s.
    std::vector<double> switch_times(std::size_t axis = 0) const {
        return copied([&](double *out, std::size_t capacity, std::size_t *length) {
            return reachplan_trajectory_switch_times(get(), axis, out, capacity, length);
        });
    }

    // Re-plan this handle in place (the control-loop call, no allocation): minimum effort as
    // reachplan::minimum_effort. On failure it throws and keeps its movement.
    void replan_minimum_effort(const std::vector<double> &start, const std::vector<double> &end, double duration,
                               const reachplan_minimum_effort_options &options = reachplan_minimum_effort_options_default()) {
        detail::require_axes("end", end, start.size());
        check(reachplan_minimum_effort_into(start.size(), start.data(), end.data(), duration, &options, handle_.get()));
    }

    // Re-plan this handle in place: minimum time with |x^(n)| <= max_control (one value per axis).
    void replan_minimum_time(const std::vector<double> &start, const std::vector<double> &end,
                             const std::vector<double> &max_control, double order = 3.0, double start_time = 0.0) {
        const reachplan_minimum_time_options options = detail::bounded_time_options(start, end, max_control, order, start_time);
        check(reachplan_minimum_time_into(start.size(), start.data(), end.data(), &options, handle_.get()));
    }

    // Passage times of the via points (empty without via points), s.
    std::vector<double> via_times() const {
        return copied([&](double *out, std::size_t capacity, std::size_t *length) {
            return reachplan_trajectory_via_times(get(), out, capacity, length);
        });
    }

private:
    struct deleter {
        void operator()(reachplan_trajectory *handle) const noexcept { reachplan_trajectory_free(handle); }
    };

    template <typename T, typename F> T read(F function) const {
        T value{};
        check(function(get(), &value));
        return value;
    }

    template <typename F> static std::vector<double> copied(F copy) {
        std::size_t length = 0;
        check(copy(nullptr, 0, &length));
        std::vector<double> out(length);
        if (length > 0) {
            check(copy(out.data(), out.size(), &length));
        }
        return out;
    }

    std::unique_ptr<reachplan_trajectory, deleter> handle_;
};

namespace detail {
template <typename F> trajectory planned(F plan) {
    reachplan_trajectory *handle = nullptr;
    check(plan(&handle));
    return trajectory(handle);
}
}  // namespace detail

// Minimum effort of order options.order from start to end (one value per axis) in duration s.
inline trajectory minimum_effort(const std::vector<double> &start, const std::vector<double> &end, double duration,
                                 const reachplan_minimum_effort_options &options = reachplan_minimum_effort_options_default()) {
    detail::require_axes("end", end, start.size());
    return detail::planned([&](reachplan_trajectory **out) {
        return reachplan_minimum_effort(start.size(), start.data(), end.data(), duration, &options, out);
    });
}

// The Beta profile I_s(a, b) (eq. 17).
inline trajectory beta_profile(const std::vector<double> &start, const std::vector<double> &end, double duration, double a,
                               double b, const reachplan_beta_profile_options &options = reachplan_beta_profile_options_default()) {
    detail::require_axes("end", end, start.size());
    return detail::planned([&](reachplan_trajectory **out) {
        return reachplan_beta_profile(start.size(), start.data(), end.data(), duration, a, b, &options, out);
    });
}

// Minimum time with |x^(n)| <= max_control (one value per axis).
inline trajectory minimum_time(const std::vector<double> &start, const std::vector<double> &end,
                               const std::vector<double> &max_control, double order = 3.0, double start_time = 0.0) {
    const reachplan_minimum_time_options options = detail::bounded_time_options(start, end, max_control, order, start_time);
    return detail::planned([&](reachplan_trajectory **out) {
        return reachplan_minimum_time(start.size(), start.data(), end.data(), &options, out);
    });
}

// Minimum time with the given duration (the smallest bound achieving it).
inline trajectory minimum_time_with_duration(const std::vector<double> &start, const std::vector<double> &end, double duration,
                                             double order = 3.0, double start_time = 0.0) {
    detail::require_axes("end", end, start.size());
    reachplan_minimum_time_options options = reachplan_minimum_time_options_default();
    options.order = order;
    options.start_time = start_time;
    options.duration = &duration;
    return detail::planned([&](reachplan_trajectory **out) {
        return reachplan_minimum_time(start.size(), start.data(), end.data(), &options, out);
    });
}

// Minimum effort of order n - 1 subject to |x^(n)| <= max_control (one value per axis).
inline trajectory bounded_effort(const std::vector<double> &start, const std::vector<double> &end, double duration,
                                 const std::vector<double> &max_control,
                                 const reachplan_bounded_effort_options &options = reachplan_bounded_effort_options_default()) {
    detail::require_axes("end", end, start.size());
    detail::require_axes("max_control", max_control, start.size());
    return detail::planned([&](reachplan_trajectory **out) {
        return reachplan_bounded_effort(start.size(), start.data(), end.data(), duration, max_control.data(), &options, out);
    });
}

// The double-step target jump (Flash and Henis 1991).
inline trajectory target_jump(const std::vector<double> &start, const std::vector<double> &first_target,
                              const std::vector<double> &second_target, double duration, double jump_time,
                              const reachplan_target_jump_options &options = reachplan_target_jump_options_default()) {
    detail::require_axes("first_target", first_target, start.size());
    detail::require_axes("second_target", second_target, start.size());
    return detail::planned([&](reachplan_trajectory **out) {
        return reachplan_target_jump(start.size(), start.data(), first_target.data(), second_target.data(), duration, jump_time,
                                     &options, out);
    });
}

// The superposition of the parts (they stay owned by the caller).
inline trajectory superpose(const std::vector<const trajectory *> &parts) {
    std::vector<const reachplan_trajectory *> handles;
    handles.reserve(parts.size());
    for (const trajectory *part : parts) {
        handles.push_back(part == nullptr ? nullptr : part->get());
    }
    return detail::planned([&](reachplan_trajectory **out) { return reachplan_superpose(handles.data(), handles.size(), out); });
}

}  // namespace reachplan

#endif  // REACHPLAN_HPP
