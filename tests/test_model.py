"""The task model, the Gaussian functions and the sampling of Definitions 1-4."""

import json

import numpy as np
import pytest
from scipy import integrate, stats

from apbi_lite import gaussian
from apbi_lite.errors import InputError
from apbi_lite.readings import DEFAULT, Reading
from apbi_lite.sampling import sampling_boundary, seeded, uniform_samples
from apbi_lite.task import load_task, paper_task, task_from_dict


def test_paper_task_is_table_1():
    t = paper_task()
    assert t.axes == ("x", "y", "z")
    assert t.main == {"x": (35, 44), "y": (40, 44), "z": (36, 42)}
    assert [o["x"] for o in t.observers] == [(33, 40), (31, 47), (32, 42)]
    assert [o["y"] for o in t.observers] == [(41, 44), (37, 41), (40, 47)]
    assert [o["z"] for o in t.observers] == [(33, 40), (38, 45), (39, 46)]
    assert t.ranges == {"x": (0, 150), "y": (0, 300), "z": (0, 150)}


def test_task_round_trips_through_json(tmp_path):
    path = tmp_path / "task.json"
    path.write_text(json.dumps(paper_task().to_dict()))
    assert load_task(path) == paper_task()


def test_gamma_defaults_and_is_read():
    d = paper_task().to_dict()
    del d["gamma"]
    assert task_from_dict(d).gamma == 0.95
    d["gamma"] = 0.5
    assert task_from_dict(d).gamma == 0.5


def test_pdf_matches_scipy():
    u = np.linspace(-5, 60, 101)
    np.testing.assert_allclose(gaussian.pdf(u, 20.0, 3.5), stats.norm(20.0, 3.5).pdf(u), rtol=1e-12)


@pytest.mark.parametrize("u, mean, sd", [(0.0, 0.0, 1.0), (np.arange(5), 2, 1), (0.0, 0.0, np.array([1.0, 2.0, 3.0])),
                                         (np.linspace(0, 150, 33)[:, None, None], np.array([[36.0], [42.0]]),
                                          np.array([[2.0, 3.5]]))])
def test_pdf_is_the_textbook_arithmetic_to_the_last_bit_in_every_broadcast_shape(u, mean, sd):
    """pdf reuses its arrays in place; every result, recorded ones included, rests on its
    being the same arithmetic as the formula written out."""
    z = (np.asarray(u, dtype=float) - mean) / sd
    expected = np.exp(-0.5 * z * z) / (sd * gaussian.SQRT_2PI)
    got = gaussian.pdf(u, mean, sd)
    assert np.shape(got) == np.shape(expected) and np.array_equal(got, expected)
    assert isinstance(got, np.ndarray) == isinstance(expected, np.ndarray)


def test_interval_becomes_midpoint_and_rule_width():
    mean, sd = gaussian.from_interval(35, 44, DEFAULT.sigma_divisor)
    assert mean == 39.5 and sd == pytest.approx(9 / 4)
    assert Reading(sigma="uniform-variance").sigma_divisor == pytest.approx(np.sqrt(12))


def test_product_of_gaussians_is_the_scaled_gaussian_pointwise():
    x = np.linspace(20, 60, 201)
    scale, m, s = gaussian.product(38.0, 2.0, 41.0, 3.0)
    np.testing.assert_allclose(scale * gaussian.pdf(x, m, s), gaussian.pdf(x, 38, 2) * gaussian.pdf(x, 41, 3),
                               rtol=1e-12)


def test_mass_is_the_integral_of_the_pdf():
    numeric, _ = integrate.quad(lambda u: gaussian.pdf(u, 3.0, 2.0), 0, 150)
    assert gaussian.mass(3.0, 2.0, 0, 150) == pytest.approx(numeric, rel=1e-10)


def test_sampling_boundary_is_definition_1():
    assert sampling_boundary(paper_task()) == (0, 150)


def test_shared_samples_are_one_set_for_every_axis_and_whole_mm():
    x, y, z = uniform_samples(paper_task(), 54, 7)
    assert np.array_equal(x, y) and np.array_equal(y, z)
    assert np.all(x == np.round(x)) and x.min() >= 0 and x.max() <= 150


def test_per_axis_samples_cover_each_range():
    r = DEFAULT.with_(sample_sets="per-axis", rounding="none")
    x, y, z = uniform_samples(paper_task(), 5000, 1, r)
    assert not np.array_equal(x, z)
    assert y.max() > 200 and y.max() <= 300 and x.max() <= 150


def test_samples_are_nested_across_counts_and_seeded():
    small = uniform_samples(paper_task(), 54, [3, 4])
    large = uniform_samples(paper_task(), 300, [3, 4])
    np.testing.assert_array_equal(small[0], large[0][:, :54])
    np.testing.assert_array_equal(uniform_samples(paper_task(), 20, 3)[0], small[0][0, :20])
    assert not np.array_equal(small[0][0], small[0][1])


def test_seeded_generators_draw_what_default_rng_of_each_seed_draws():
    # the streams the recorded studies were made with: one generator restored to each
    # seed's starting state, seeds repeated, large and in any order, after draws of any size
    seeds = [0, 7, 7, 2 ** 63, 3, 0]
    sizes = [(3, 30, 2), (5,), (2, 400), (1,), (3, 1), (7, 7)]
    for rng, s, size in zip(seeded(seeds), seeds, sizes):
        np.testing.assert_array_equal(rng.random(size), np.random.default_rng(s).random(size))


def test_a_negative_seed_is_an_input_error():
    with pytest.raises(InputError, match="^seed:"):
        uniform_samples(paper_task(), 5, -1)


def test_an_unknown_reading_option_is_an_input_error():
    with pytest.raises(InputError, match="reading.backup"):
        Reading(backup="average")
