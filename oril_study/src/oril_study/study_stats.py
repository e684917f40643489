"""Significance tests of the study's claims: a linear contrast of seed means
(a difference of two agents, the mean of per-task differences, a change
against a change) tested with Welch's t and its Welch-Satterthwaite degrees
of freedom. Plain Python: the study's report needs no scipy."""

import collections
import math
import statistics

# Two-sided level at which a difference counts as "beyond noise".
ALPHA = 0.05

Contrast = collections.namedtuple(
    "Contrast", "estimate standard_error df t p")


def _continued_fraction(a, b, x):
    """Continued fraction of the regularised incomplete beta function
    (modified Lentz's method); converges fast for x < (a + 1) / (a + b + 2)."""
    tiny = 1e-300
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    result = d
    for m in range(1, 500):
        for numerator in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                          -(a + m) * (a + b + m) * x /
                          ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1.0 + numerator * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + numerator / c
            c = c if abs(c) > tiny else tiny
            result *= c * d
        if abs(c * d - 1.0) < 1e-15:
            break
    return result


def regularized_beta(x, a, b):
    """I_x(a, b), the regularised incomplete beta function, 0 <= x <= 1."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    log_front = (math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) +
                 a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(log_front) * _continued_fraction(a, b, x) / a
    return 1.0 - math.exp(log_front) * _continued_fraction(b, a, 1.0 - x) / b


def two_sided_p(t, df):
    """P(|T| >= |t|) for Student's t with `df` (real, > 0) degrees of
    freedom."""
    if math.isinf(t):
        return 0.0
    return regularized_beta(df / (df + t * t), df / 2.0, 0.5)


def contrast(terms):
    """Welch's test of sum_i c_i * mean(x_i) = 0 over independent groups.

    `terms`: (coefficient c_i, seed scores x_i) pairs. The variance of the
    estimate is sum_i c_i^2 s_i^2 / n_i, its degrees of freedom the
    Welch-Satterthwaite value. None when the data cannot be tested: a group
    with fewer than two seeds, or no spread across seeds at all."""
    terms = [(c, list(x)) for c, x in terms if c != 0]
    if not terms or any(len(x) < 2 for _, x in terms):
        return None
    estimate = sum(c * statistics.mean(x) for c, x in terms)
    parts = [(c * c * statistics.variance(x) / len(x), len(x))
             for c, x in terms]
    variance = sum(v for v, _ in parts)
    if variance <= 0.0:
        return None
    df = variance ** 2 / sum(v * v / (n - 1) for v, n in parts)
    se = math.sqrt(variance)
    t = estimate / se
    return Contrast(estimate, se, df, t, two_sided_p(t, df))


def difference(a, b):
    """Welch's two-sample test of mean(a) - mean(b)."""
    return contrast([(1.0, a), (-1.0, b)])


def mean_of_differences(pairs):
    """The mean over tasks of per-task differences mean(a_k) - mean(b_k),
    with the standard error of that mean (not of the sum)."""
    k = len(pairs)
    terms = []
    for a, b in pairs:
        terms += [(1.0 / k, a), (-1.0 / k, b)]
    return contrast(terms)


def beyond_noise(test):
    """True when the test rejects a zero difference at ALPHA."""
    return test is not None and test.p < ALPHA


def describe(test):
    """The test in words: estimate, standard error, t, df, p and verdict."""
    if test is None:
        return "not testable (a group has one seed, or no spread)"
    p = "p < 0.001" if test.p < 0.001 else "p = %.3f" % test.p
    return "standard error %.1f, Welch t = %.2f, df %.1f, %s: %s" % (
        test.standard_error, test.t, test.df, p,
        "beyond noise at 5%" if beyond_noise(test) else "within noise")
