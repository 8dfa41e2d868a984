//! The segment of a via-point movement in Hermite form: on a segment of normalised width w,
//! local time u in [0, 1], the degree-(2n-1) polynomial is fixed by its scaled Hermite data
//! `y = (y_0(0..n-1), y_1(0..n-1))`, `y_e^(i) = w^i X^(i)` (X^(i) the derivatives with respect
//! to the movement's normalised time s at the two ends of the segment). Its effort is
//! `1/2 int (X^(n))^2 ds = 1/2 w^(1-2n) y^T K y` with the **stiffness** `K` of order n, and its
//! top derivative `X^(2n-1) = w^(1-2n) l . y`.
//!
//! `K` and `l` are computed exactly, in rational arithmetic, from the triangular
//! Hermite-to-Bernstein map (docs/notation.md), the n-th difference of the Bernstein
//! coefficients and the Gram matrix of the degree-(n-1) Bernstein basis, then rounded once
//! to float64 and cached per order: no monomials, no Hilbert-type inverse.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, ToPrimitive, Zero};
use std::sync::{Arc, OnceLock};

/// The exact segment matrices of one order, rounded to float64.
#[derive(Debug)]
pub(crate) struct Segment {
    /// `K`, 2n x 2n row-major; the data are ordered (start 0..n-1, end 0..n-1).
    pub stiffness: Vec<f64>,
    /// `l`, 2n entries: the constant (2n-1)-th derivative of the polynomial with unit data.
    pub top: Vec<f64>,
}

fn binomial(n: usize, k: usize) -> BigInt {
    let mut v = BigInt::one();
    for i in 0..k {
        v = v * BigInt::from(n - i) / BigInt::from(i + 1);
    }
    v
}

fn factorial(n: usize) -> BigInt {
    (1..=n).fold(BigInt::one(), |a, k| a * BigInt::from(k))
}

fn rational(n: BigInt, d: BigInt) -> BigRational {
    BigRational::new(n, d)
}

fn to_f64(x: &BigRational) -> f64 {
    x.to_f64().unwrap_or(f64::NAN)
}

impl Segment {
    fn new(n: usize) -> Segment {
        let size = 2 * n;
        let degree = 2 * n - 1;
        // Hermite map M (Bernstein coefficients b = M y), exact:
        // b_j = sum_{i<=j} C(j,i) (N-i)!/N! y0_i, b_(N-j) = sum_{i<=j} C(j,i) (-1)^i (N-i)!/N! y1_i.
        let zero = BigRational::zero();
        let mut map = vec![vec![zero.clone(); size]; degree + 1];
        let n_factorial = factorial(degree);
        for j in 0..n {
            for i in 0..=j {
                let value = rational(binomial(j, i) * factorial(degree - i), n_factorial.clone());
                map[j][i] = value.clone();
                map[degree - j][n + i] = if i % 2 == 0 { value } else { -value };
            }
        }
        // n-th derivative: d_k = N!/(N-n)! sum_l (-1)^(n-l) C(n,l) b_(k+l), degree n - 1.
        let falling = rational(factorial(degree), factorial(degree - n));
        let m = n - 1;
        let derivative: Vec<Vec<BigRational>> = (0..=m)
            .map(|k| {
                (0..size)
                    .map(|c| {
                        let mut sum = BigRational::zero();
                        for l in 0..=n {
                            let sign = if (n - l) % 2 == 0 { BigInt::one() } else { -BigInt::one() };
                            sum += BigRational::from_integer(sign * binomial(n, l)) * &map[k + l][c];
                        }
                        sum * &falling
                    })
                    .collect()
            })
            .collect();
        // Gram matrix of the degree-m Bernstein basis: C(m,i) C(m,j) / ((2m+1) C(2m, i+j)).
        let gram = |i: usize, j: usize| {
            rational(binomial(m, i) * binomial(m, j), BigInt::from(2 * m + 1) * binomial(2 * m, i + j))
        };
        let mut stiffness = vec![0.0; size * size];
        for r in 0..size {
            for c in r..size {
                let mut sum = BigRational::zero();
                for i in 0..=m {
                    if derivative[i][r].is_zero() {
                        continue;
                    }
                    for j in 0..=m {
                        sum += &derivative[i][r] * gram(i, j) * &derivative[j][c];
                    }
                }
                let value = to_f64(&sum);
                stiffness[r * size + c] = value;
                stiffness[c * size + r] = value;
            }
        }
        // Top derivative: N! sum_l (-1)^(N-l) C(N,l) b_l.
        let top = (0..size)
            .map(|c| {
                let mut sum = BigRational::zero();
                for (l, row) in map.iter().enumerate() {
                    let sign = if (degree - l) % 2 == 0 { BigInt::one() } else { -BigInt::one() };
                    sum += BigRational::from_integer(sign * binomial(degree, l)) * &row[c];
                }
                to_f64(&(sum * BigRational::from_integer(n_factorial.clone())))
            })
            .collect();
        Segment { stiffness, top }
    }

    /// The cached matrices of order n (1 to [`super::MAX_VIA_ORDER`]), computed once per order.
    pub(crate) fn of_order(n: usize) -> Arc<Segment> {
        static CACHE: [OnceLock<Arc<Segment>>; super::MAX_VIA_ORDER + 1] = [const { OnceLock::new() }; super::MAX_VIA_ORDER + 1];
        CACHE[n].get_or_init(|| Arc::new(Segment::new(n))).clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stiffness_of_minimum_acceleration_is_the_cubic_hermite_one() {
        // Cubic Hermite on [0, 1]: int (y'')^2 = y^T K y with the textbook matrix
        // [[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]] (data p0, v0, p1, v1).
        let segment = Segment::of_order(2);
        let expected = [12.0, 6.0, -12.0, 6.0, 6.0, 4.0, -6.0, 2.0, -12.0, -6.0, 12.0, -6.0, 6.0, 2.0, -6.0, 4.0];
        assert_eq!(segment.stiffness, expected);
        // x''' of the cubic with unit data: p0 -> 12, v0 -> 6, p1 -> -12, v1 -> 6.
        assert_eq!(segment.top, [12.0, 6.0, -12.0, 6.0]);
    }

    #[test]
    fn rest_to_rest_effort_is_the_closed_form() {
        // Data (0, 0, .., 1, 0, ..): y^T K y = (2n-1)!(2n-2)!/((n-1)!)^2 (docs/notation.md).
        for n in 1..=12usize {
            let segment = Segment::of_order(n);
            let k = segment.stiffness[n * 2 * n + n];
            let f = |k: usize| (1..=k).map(|v| v as f64).product::<f64>();
            let closed = f(2 * n - 1) * f(2 * n - 2) / (f(n - 1) * f(n - 1));
            assert!((k - closed).abs() <= 1e-15 * closed, "n={n}: {k} vs {closed}");
        }
    }
}
