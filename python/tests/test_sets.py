"""Set classes against values computed by hand (Section 2.2)."""
import math

import numpy as np
import pytest

import safeset
from safeset import HPolytope, Interval, Zonotope


def test_zonotope_arrays_follow_numpy_conventions():
    z = Zonotope([1.0, 0.0], np.array([[1.0, 1.0, 0.0], [0.0, 1.0, 2.0]]))
    assert isinstance(z.center, np.ndarray) and z.center.shape == (2,)
    assert z.generators.shape == (2, 3)  # one generator per column
    assert (z.dim, z.num_generators, z.order) == (2, 3, 1.5)
    np.testing.assert_array_equal(z.generators[:, 2], [0.0, 2.0])
    z.generators[0, 0] = 99.0  # getters return copies
    assert z.generators[0, 0] == 1.0
    assert Zonotope([1.0, 2.0]).num_generators == 0
    assert repr(z) == "Zonotope(dim=2, generators=3)"


def test_zonotope_operations():
    z = Zonotope([1.0, 0.0], [[1.0, 1.0], [0.0, 1.0]])
    box = z.interval_hull()
    np.testing.assert_allclose(box.lower, [-1.0, -1.0])
    np.testing.assert_allclose(box.upper, [3.0, 1.0])
    assert z.support(np.array([1.0, 0.0])) == pytest.approx(3.0)
    M = np.array([[2.0, 0.0], [0.0, -1.0]])
    mapped = M @ z
    np.testing.assert_allclose(mapped.center, [2.0, 0.0])
    np.testing.assert_allclose(mapped.generators, M @ z.generators)
    np.testing.assert_allclose((2 * z).generators, 2 * z.generators)
    np.testing.assert_allclose((z + np.array([1.0, 1.0])).center, [2.0, 1.0])
    np.testing.assert_allclose((np.array([1.0, 1.0]) + z).center, [2.0, 1.0])
    s = z + Zonotope([0.0, 1.0], np.eye(2))
    assert s.num_generators == 4
    np.testing.assert_allclose(s.center, [1.0, 1.0])
    p = z.cartesian_product(Zonotope([5.0], [[1.0]]))
    assert (p.dim, p.num_generators) == (3, 3)
    np.testing.assert_allclose(p.project(2, 1).center, [5.0])
    assert z.contains([1.9, 0.0]) and not z.contains([2.1, 0.0])  # on y = 0: x in [0, 2]
    lam = z.parameter_vector([1.0, 0.0])
    np.testing.assert_allclose(z.point_at(lam), [1.0, 0.0], atol=1e-9)


def test_vertices_of_a_square():
    square = Zonotope(np.zeros(2), np.eye(2))
    v = square.vertices()
    assert v.shape == (4, 2)
    assert {tuple(np.round(p, 12)) for p in v} == {(-1, -1), (1, -1), (1, 1), (-1, 1)}


@pytest.mark.parametrize("method", ["girard", "pca", "combastel", "box"])
def test_reduce_encloses(method):
    rng = np.random.default_rng(7)
    z = Zonotope(rng.normal(size=3), rng.normal(size=(3, 12)))
    reduced = z.reduce(method, 2)
    assert reduced.num_generators <= 6
    assert safeset.is_contained(z, reduced)  # (2.15) certificate: a proof
    assert safeset.reduce(z, method, 2).num_generators == reduced.num_generators
    for d in rng.normal(size=(20, 3)):
        assert reduced.support(d) >= z.support(d) - 1e-9


def test_reduce_unknown_method_names_the_accepted_ones():
    with pytest.raises(safeset.InvalidInputError, match="girard"):
        Zonotope(np.zeros(2), np.eye(2)).reduce("cora", 1)


def test_interval_polytope_ellipsoid():
    box = Interval([-1.0, -2.0], [1.0, 2.0])
    np.testing.assert_allclose(box.radius, [1.0, 2.0])
    assert box.contains([0.5, -1.5]) and not box.contains([1.5, 0.0])
    np.testing.assert_allclose(box.to_zonotope().generators, np.diag([1.0, 2.0]))
    P = box.to_polytope()
    assert (P.dim, P.num_halfspaces) == (2, 4)
    center, radius = P.chebyshev_ball()
    assert radius == pytest.approx(1.0)
    np.testing.assert_allclose(P.box_enclosure().upper, [1.0, 2.0], atol=1e-9)
    assert P.vertices().shape == (4, 2)
    assert not P.is_empty()
    assert HPolytope(np.array([[1.0], [-1.0]]), [-1.0, 0.0]).is_empty()
    disk = safeset.Ellipsoid([0.0, 0.0], np.eye(2))
    assert disk.volume() == pytest.approx(math.pi)
    assert disk.support([3.0, 4.0]) == pytest.approx(5.0)


def test_containment():
    z = Zonotope([0.0, 0.0], [[0.5, 0.25], [0.0, 0.25]])
    X = Interval([-1.0, -1.0], [1.0, 1.0])
    assert safeset.is_contained(z, X)
    assert safeset.containment_margin(X, z) == pytest.approx(0.25)
    assert safeset.is_contained(z, X.to_polytope())
    np.testing.assert_allclose(safeset.containment_slack(X.to_polytope(), z), [0.25, 0.75, 0.25, 0.75])
    c = safeset.contained_in(z, X.to_zonotope())
    assert c["contained"] and c["scaling"] == pytest.approx(0.75)
    assert c["gamma_matrix"].shape == (2, 2)
    assert safeset.hausdorff_distance(2 * X.to_zonotope(), X) == pytest.approx(1.0)


def test_dict_round_trip_and_messages():
    z = Zonotope([1.0, 2.0], [[1.0, 0.0, 3.0], [0.0, 1.0, 4.0]])
    d = z.to_dict()
    assert d == {"center": [1.0, 2.0], "generators": [[1.0, 0.0], [0.0, 1.0], [3.0, 4.0]]}
    back = Zonotope.from_dict(d)
    np.testing.assert_array_equal(back.generators, z.generators)
    assert Interval.from_dict({"lower": [0], "upper": [1]}).dim == 1
    with pytest.raises(safeset.InvalidInputError, match="^zonotope: "):
        Zonotope.from_dict({"center": [1.0]})


def test_invalid_sets_raise_value_errors():
    with pytest.raises(ValueError):
        Zonotope([0.0, 0.0], np.ones((3, 1)))
    with pytest.raises(safeset.InvalidInputError):
        Interval([1.0], [0.0])
    with pytest.raises(safeset.InvalidInputError):
        Zonotope([math.nan], [[1.0]])
    with pytest.raises(safeset.InfeasibleError):
        Zonotope(np.zeros(2), np.eye(2)).parameter_vector([2.0, 0.0])


def test_sets_pickle_and_copy():
    import copy
    import pickle

    z = Zonotope([1.0, 2.0], [[1.0, 0.5], [0.0, 1.0]])
    for s in (z, z.interval_hull(), z.interval_hull().to_polytope(), safeset.Ellipsoid([0.0], [[4.0]])):
        back = pickle.loads(pickle.dumps(s))
        assert type(back) is type(s) and repr(back) == repr(s)
    np.testing.assert_array_equal(copy.deepcopy(z).generators, z.generators)
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(z)).center, z.center)
