"""Independent high-precision reference of the minimum-time model, shared by the tests.

Recipe: the switchings tau_i = sin^2(pi i / 2n) in mpmath at 50 digits and an exact forward
integration of the chain x^(n) = (-1)^i Ubar from rest, interval by interval (Taylor steps are
exact for polynomials), Ubar = 2^(2(n-1)) (n-1)!. No code shared with reachplan.
"""

import mpmath as mp

DPS = 50


def bang_bang_nodes(n: int):
    """(tau, Ubar, states): mpmath switchings, control magnitude and the state
    (x, x', ..., x^(n-1)) at every tau_i of the normalised bang-bang movement."""
    with mp.workdps(DPS):
        tau = [mp.sin(mp.pi * i / (2 * n)) ** 2 for i in range(n + 1)]
        tau[n] = mp.mpf(1)
        ubar = mp.mpf(4) ** (n - 1) * mp.factorial(n - 1)
        state = [mp.mpf(0)] * n
        states = [state]
        for i in range(n):
            h = tau[i + 1] - tau[i]
            u = ubar * (-1) ** i
            full = state + [u]
            state = [mp.fsum(full[k + p] * h ** p / mp.factorial(p) for p in range(n + 1 - k))
                     for k in range(n)]
            states.append(state)
        return tau, ubar, states


def bang_bang_value(nodes, s, k: int):
    """The k-th derivative of the reference at normalised time s (mpmath)."""
    tau, ubar, states = nodes
    n = len(tau) - 1
    with mp.workdps(DPS):
        s = mp.mpf(s)
        if k > n:
            return mp.mpf(0)
        i = max(j for j in range(n) if tau[j] <= s)
        full = states[i] + [ubar * (-1) ** i]
        h = s - tau[i]
        return mp.fsum(full[k + p] * h ** p / mp.factorial(p) for p in range(n + 1 - k))


def closed_form_midpoint_velocity(n: int):
    """docs/corrections.md: vbar(1/2) = 2^(n-1) [1 + 2 sum_(1 <= s < n/2) (-1)^s cos^(n-1)(pi s / n)]."""
    with mp.workdps(DPS):
        total = 1 + 2 * mp.fsum((-1) ** s * mp.cos(mp.pi * s / n) ** (n - 1)
                                for s in range(1, n) if 2 * s < n)
        return mp.mpf(2) ** (n - 1) * total


def bang_bang_effort(n: int, m: int):
    """int_0^1 (xbar^(m))^2 ds of the normalised bang-bang movement (mpmath quadrature on
    each polynomial piece: exact to the working precision)."""
    nodes = bang_bang_nodes(n)
    tau = nodes[0]
    with mp.workdps(DPS):
        return mp.fsum(mp.quad(lambda s: bang_bang_value(nodes, s, m) ** 2, [tau[i], tau[i + 1]])
                       for i in range(n))
