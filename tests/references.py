"""Independent high-precision references for the Section II tests (mpmath, sympy).

Nothing here calls reachplan: every value is computed from the mathematics directly, so a
test comparing reachplan against these functions can fail.

Recipes
-------
- Rest-to-rest minimum effort of order n (paper eq. 16): ``xbar(s) = I_s(n, n)``, the
  regularized incomplete Beta function, ``mpmath.betainc(n, n, 0, s, regularized=True)``.
- Its derivatives: ``xbar^(nu)(s) = d^(nu-1)/ds^(nu-1) [s^(a-1) (1-s)^(b-1)] / B(a, b)`` with
  ``mpmath.diff`` (which differentiates at raised working precision) of the Beta density.
- General boundary states (paper eq. 5): the degree 2n-1 polynomial fixed by its derivatives
  0..n-1 at both ends (two-point Hermite data), from the confluent Vandermonde system in the
  monomial basis solved by ``mpmath.lu_solve`` at ``40 + 3 n`` digits. The monomial system's
  condition number grows like e^(3.5 n) < 10^(1.6 n), so at least 38 digits survive.
- Effort cost: ``1/2 int_0^T (x^(n))^2 dt`` by ``mpmath.quad`` of the squared n-th derivative
  of that polynomial.
"""

from __future__ import annotations

from fractions import Fraction
from math import factorial

import mpmath as mp

DIGITS = 50


def beta_derivative(a, b, s, nu):
    """The nu-th derivative of I_s(a, b) at s in (0, 1) (s = 0 or 1 allowed for nu = 0 or where
    the derivative is finite), as an mpf at 50 digits."""
    with mp.workdps(DIGITS):
        a, b, s = mp.mpf(a), mp.mpf(b), mp.mpf(s)
        if nu == 0:
            return mp.betainc(a, b, 0, s, regularized=True)
        density = lambda x: x ** (a - 1) * (1 - x) ** (b - 1) / mp.beta(a, b)  # noqa: E731
        if nu == 1:
            return density(s)
        return mp.diff(density, s, nu - 1)


def table1_peak_velocity(n: int) -> Fraction:
    """Normalised peak velocity xbar'(1/2) of the rest-to-rest minimum-effort model of order n:
    (2n-1)! / ((n-1)!^2 4^(n-1)) (paper Table I, minimum-effort column), an exact rational."""
    return Fraction(factorial(2 * n - 1), factorial(n - 1) ** 2 * 4 ** (n - 1))


def rest_to_rest_cost(n: int, distance, duration):
    """The closed form 1/2 L^2 T^(1-2n) (2n-1)! (2n-2)! / ((n-1)!)^2 (docs/corrections.md) as an mpf."""
    with mp.workdps(DIGITS):
        integral = mp.mpf(factorial(2 * n - 1) * factorial(2 * n - 2)) / factorial(n - 1) ** 2
        return integral * mp.mpf(distance) ** 2 / 2 * mp.mpf(duration) ** (1 - 2 * n)


class HermitePolynomial:
    """The degree 2n-1 polynomial p(t) on [0, T] with p^(i)(0) = initial[i],
    p^(i)(T) = final[i] for i = 0..n-1 (time derivatives), at 40 + 3n digits.

    The polynomial is built in s = t/T (derivatives d_i = x^(i) T^i) in the monomial basis by
    solving the confluent Vandermonde system with mpmath; derivative nu in time is
    p_s^(nu)(s) / T^nu.
    """

    def __init__(self, initial, final, duration):
        self.order = n = len(initial)
        assert len(final) == n
        self.digits = 40 + 3 * n
        degree = 2 * n - 1
        with mp.workdps(self.digits):
            self.duration = T = mp.mpf(duration)
            matrix = mp.matrix(2 * n, 2 * n)
            rhs = mp.matrix(2 * n, 1)
            for i in range(n):
                matrix[i, i] = mp.factorial(i)
                rhs[i] = mp.mpf(initial[i]) * T**i
                for k in range(i, degree + 1):
                    matrix[n + i, k] = mp.factorial(k) / mp.factorial(k - i)
                rhs[n + i] = mp.mpf(final[i]) * T**i
            solution = mp.lu_solve(matrix, rhs)
            self.coefficients = [solution[k] for k in range(degree + 1)]

    def _derivative_coefficients(self, nu):
        cache = self.__dict__.setdefault("_derivatives", {})
        if nu not in cache:
            c = list(self.coefficients)
            for _ in range(nu):
                c = [k * c[k] for k in range(1, len(c))] or [mp.mpf(0)]
            cache[nu] = c
        return cache[nu]

    def __call__(self, t, nu=0):
        """The nu-th time derivative at time t, as an mpf."""
        with mp.workdps(self.digits):
            c = self._derivative_coefficients(nu)
            s = mp.mpf(t) / self.duration
            value = mp.mpf(0)
            for coefficient in reversed(c):
                value = value * s + coefficient
            return value / self.duration**nu

    def effort(self):
        """1/2 int_0^T (p^(n)(t))^2 dt by mpmath.quad."""
        with mp.workdps(self.digits):
            n = self.order
            return mp.quad(lambda t: self(t, n) ** 2, [0, self.duration]) / 2
