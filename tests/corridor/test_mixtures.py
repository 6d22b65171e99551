"""apbi_lite.corridor.mixtures: <b, alpha>, products, convolution and compression, each
against numerical integration of the densities (scipy's adaptive quadrature)."""

import numpy as np
import pytest
from scipy.integrate import quad

from apbi_lite.corridor import mixtures
from apbi_lite.corridor.mixtures import (
    Mixture,
    compress,
    density,
    inner,
    inner_table,
    mixture,
    padded,
    product,
    quadrature_inner,
)

RNG = np.random.default_rng(7)


def random_mixture(n: int, signed: bool) -> Mixture:
    weights = RNG.normal(size=n) if signed else RNG.random(n) + 0.1
    return mixture(weights, RNG.uniform(-15, 15, n), RNG.uniform(0.05, 40, n))


def by_quad(f, g) -> float:
    return quad(lambda s: float(density(f, s) * density(g, s)), -np.inf, np.inf, limit=400, epsabs=1e-13)[0]


@pytest.mark.parametrize("case", range(6))
def test_inner_product_closed_form_matches_quadrature_to_1e_3(case):
    b, alpha = random_mixture(4, signed=False), random_mixture(9, signed=True)
    closed, numeric = float(inner(b, alpha)), by_quad(b, alpha)
    assert abs(closed - numeric) <= 1e-3 * abs(numeric)


def test_two_one_component_mixtures_overlap_as_a_gaussian_of_the_summed_variances():
    b, alpha = mixture([1.0], [2.0], [3.0]), mixture([-2.0], [-1.0], [1.0])
    expected = -2.0 * np.exp(-9 / 8) / np.sqrt(2 * np.pi * 4)
    assert float(inner(b, alpha)) == pytest.approx(expected, rel=1e-12)


def test_inner_table_and_the_trapezoid_rule_agree_with_the_pairwise_closed_form():
    beliefs = padded([random_mixture(n, False) for n in (1, 3, 4)], 4)
    alphas = padded([random_mixture(n, True) for n in (2, 9)], 9)
    table = inner_table(beliefs, alphas)
    assert table.shape == (3, 2)
    assert table[2, 1] == pytest.approx(float(inner(beliefs[2], alphas[1])), rel=1e-12)
    s = np.linspace(-80, 80, 40001)
    assert np.allclose(quadrature_inner(beliefs[:, None], alphas[None, :], s), table, rtol=1e-6, atol=1e-12)


def test_product_is_the_pointwise_product_and_shift_is_the_convolution():
    f, g = random_mixture(3, True), random_mixture(2, False)
    s = np.linspace(-20, 20, 81)
    assert np.allclose(density(product(f, g), s), density(f, s) * density(g, s), rtol=1e-10, atol=1e-14)
    moved = f.shifted(2.0, 0.05)
    for x in (-3.0, 0.5, 7.0):
        numeric = quad(lambda y, x=x: float(density(f, y)) * np.exp(-(x - y - 2) ** 2 / 0.1) / np.sqrt(0.1 * np.pi),
                       -60, 60, points=[x - 2], limit=400)[0]
        assert float(density(moved, x)) == pytest.approx(numeric, rel=1e-6, abs=1e-12)


def test_the_divergences_compression_clusters_by_are_kl_by_integration():
    # KL(p || q) = integral p log(p / q): the closed form compress uses, in place and with
    # f's log-variances given, against the integral itself; a KL with the arguments
    # swapped (q || p) differs from it where the variances differ, and is rejected
    f = mixture(np.ones(3), [-1.0, 0.5, 4.0], [0.3, 2.0, 1.0])
    means, variances = np.array([0.0, 3.0]), np.array([1.5, 0.2])
    table = mixtures._divergences(f, np.log(f.variances), means, variances)
    assert table.shape == (3, 2)

    def kl(m1, v1, m2, v2):
        def log_normal(s, m, v):  # written out: a density far in its tail underflows to 0
            return -0.5 * np.log(2 * np.pi * v) - (s - m) ** 2 / (2 * v)

        p = mixture([1.0], [m1], [v1])
        return quad(lambda s: float(density(p, s)) * (log_normal(s, m1, v1) - log_normal(s, m2, v2)),
                    m1 - 30 * np.sqrt(v1), m1 + 30 * np.sqrt(v1), limit=400)[0]

    numeric = np.array([[kl(m, v, mc, vc) for mc, vc in zip(means, variances)] for m, v in zip(f.means, f.variances)])
    swapped = np.array([[kl(mc, vc, m, v) for mc, vc in zip(means, variances)] for m, v in zip(f.means, f.variances)])
    assert np.allclose(table, numeric, rtol=1e-7, atol=1e-10)
    assert not np.allclose(table, swapped, rtol=1e-2)


def test_compression_keeps_the_signed_total_and_at_most_k_components():
    f = random_mixture(200, signed=True)
    for k in (1, 5, 20):
        c = compress(f, k)
        assert c.components <= k
        assert float(c.total()) == pytest.approx(float(f.total()), rel=1e-9, abs=1e-12)
    small = random_mixture(3, signed=True)
    assert np.array_equal(compress(small, 5).weights, small.weights)


def test_compression_recovers_well_separated_clusters_and_improves_with_k():
    centres = np.array([-12.0, -2.0, 6.0, 15.0])
    signs = np.array([1.0, -1.0, 2.0, -0.5])
    n = 25
    f = mixture(np.repeat(signs, n) / n, np.repeat(centres, n) + RNG.normal(0, 0.05, 4 * n),
                np.repeat([1.0, 0.5, 2.0, 1.5], n))
    c = compress(f, 4)
    order = np.argsort(c.means)
    assert np.allclose(c.means[order], centres, atol=0.05)
    assert np.allclose(c.weights[order], signs, atol=1e-9)
    s = np.linspace(-25, 25, 1001)
    errors = [np.abs(density(compress(f, k), s) - density(f, s)).max() for k in (1, 2, 4)]
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 0.01 * np.abs(density(f, s)).max()


def test_least_squares_weights_are_the_l2_projection_computed_on_a_grid():
    # the reference: least squares of f's values on a fine grid against the clusters'
    # Gaussians there, rows weighted by the square root of the trapezoid rule's weights
    f = random_mixture(40, signed=True)
    projected = compress(f, 6, method="least-squares")
    s = np.linspace(-80, 80, 40001)
    root = np.sqrt(np.full(len(s), s[1] - s[0]))
    basis = np.stack([density(mixture([1.0], [m], [v]), s) for m, v in zip(projected.means, projected.variances)], 1)
    reference = np.linalg.lstsq(basis * root[:, None], density(f, s) * root, rcond=None)[0]
    assert np.allclose(projected.weights, reference, rtol=1e-6, atol=1e-8)


def test_least_squares_leaves_a_residual_orthogonal_to_the_clusters_and_summed_weights_do_not():
    f = random_mixture(40, signed=True)
    grid = np.linspace(-80, 80, 40001)

    def residual_overlaps(g):  # <f - g, N_c> for each cluster Gaussian c, by quadrature
        rest = mixture(np.concatenate([f.weights, -g.weights]), np.concatenate([f.means, g.means]),
                       np.concatenate([f.variances, g.variances]))
        return np.array([quadrature_inner(rest, mixture([1.0], [m], [v]), grid) for m, v in zip(g.means, g.variances)])

    def l2_error(g):
        return np.sqrt(by_quad(f, f) - 2 * by_quad(f, g) + by_quad(g, g))

    projected, summed = compress(f, 6, method="least-squares"), compress(f, 6)
    assert np.allclose(projected.means, summed.means) and np.allclose(projected.variances, summed.variances)
    scale = np.abs(residual_overlaps(summed)).max()
    assert np.abs(residual_overlaps(projected)).max() < 1e-6 * scale  # the negative control is not orthogonal
    assert l2_error(projected) < l2_error(summed)


def test_the_quadrature_takes_its_densities_a_few_mixtures_at_a_time_with_the_same_numbers(monkeypatch):
    rng = np.random.default_rng(4)
    f = Mixture(rng.normal(size=(3, 4, 5)), rng.normal(size=(3, 4, 5)), rng.uniform(0.1, 2, size=(3, 4, 5)))
    s = np.linspace(-4, 4, 301)
    monkeypatch.setattr(mixtures, "BLOCK_ELEMENTS", 2 * len(s) * f.components)  # two of the twelve a block
    assert np.array_equal(mixtures._density_in_blocks(f, s), density(f, s))
