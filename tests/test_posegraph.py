"""The pose graph: Jacobians, a loop that pulls drifted odometry back, robust edges, bad input."""

import numpy as np
import pytest

from ladar_core.frames import compose, relative
from ladar_core.navigation.posegraph import (
    _errors_and_jacobians,
    diagonal_information,
    optimize_pose_graph,
)


def _square_run(rng, n=40, noise=0.002, turn_bias=0.01):
    """A 5 m square driven once (true poses) and odometry steps with noise and a turn bias."""
    true = np.zeros((n, 3))
    for k in range(1, n):
        true[k] = compose(true[k - 1], [0.5, 0.0, np.pi / 2 if k % 10 == 0 else 0.0])
    steps = relative(true[:-1], true[1:])
    measured = steps + rng.normal(scale=noise, size=steps.shape) + np.array([0.0, 0.0, turn_bias])
    odometry = np.zeros((n, 3))
    for k in range(1, n):
        odometry[k] = compose(odometry[k - 1], measured[k - 1])
    chain = np.c_[np.arange(n - 1), np.arange(1, n)]
    information = np.broadcast_to(np.diag([1e4, 1e4, 2500.0]), (n - 1, 3, 3))
    return true, odometry, chain, measured, information


def test_jacobians_match_finite_differences():
    rng = np.random.default_rng(0)
    poses = rng.normal(size=(8, 3))
    measured = rng.normal(size=(4, 3))
    first, second = np.arange(4), np.arange(4, 8)
    errors, jac_first, jac_second = _errors_and_jacobians(poses, first, second, measured)
    step = 1e-7
    for axis in range(3):
        for nodes, jacobian in ((first, jac_first), (second, jac_second)):
            moved = poses.copy()
            moved[nodes, axis] += step
            numeric = (_errors_and_jacobians(moved, first, second, measured)[0] - errors) / step
            np.testing.assert_allclose(numeric, jacobian[:, :, axis], atol=1e-5)


def test_a_loop_edge_pulls_the_drifted_square_back():
    rng = np.random.default_rng(1)
    true, odometry, chain, measured, information = _square_run(rng)
    loop = relative(true[0], true[-1])
    edges = np.r_[chain, [[0, len(true) - 1]]]
    solution = optimize_pose_graph(
        odometry,
        edges,
        np.r_[measured, [loop]],
        np.r_[information, [np.diag([1e4, 1e4, 1e4])]],
    )
    before = np.abs(odometry - true)[:, :2].max()
    after = np.abs(solution.poses - true)[:, :2].max()
    assert solution.converged
    assert before > 0.3
    assert after < 0.5 * before
    np.testing.assert_allclose(solution.poses[0], odometry[0], atol=1e-12)


def test_a_consistent_chain_is_left_as_it_is():
    rng = np.random.default_rng(2)
    _, odometry, chain, measured, information = _square_run(rng)
    solution = optimize_pose_graph(odometry, chain, measured, information)
    assert solution.converged and solution.iterations == 1
    np.testing.assert_allclose(solution.poses, odometry, atol=1e-9)
    np.testing.assert_allclose(solution.chi2, 0.0, atol=1e-12)


def test_a_false_robust_loop_loses_its_weight_and_the_true_one_keeps_it():
    rng = np.random.default_rng(3)
    true, odometry, chain, measured, information = _square_run(rng)
    n = len(true)
    edges = np.r_[chain, [[0, n - 1], [5, 25]]]
    loops = np.array([relative(true[0], true[n - 1]), [3.0, -2.0, 1.0]])
    robust = np.r_[np.zeros(n - 1, bool), True, True]
    info = np.r_[information, np.broadcast_to(np.diag([1e4, 1e4, 1e4]), (2, 3, 3))]
    estimate = odometry
    for scale in (1e6, 1e4, 1e3, 100.0, 10.0):
        solution = optimize_pose_graph(
            estimate, edges, np.r_[measured, loops], info, robust=robust, robust_scale=scale
        )
        estimate = solution.poses
    assert solution.weights[-2] > 0.9
    assert solution.weights[-1] < 1e-3
    assert np.abs(estimate - true)[:, :2].max() < 0.5 * np.abs(odometry - true)[:, :2].max()
    plain = optimize_pose_graph(odometry, edges, np.r_[measured, loops], info)
    assert np.abs(plain.poses - true)[:, :2].max() > np.abs(estimate - true)[:, :2].max()


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (dict(edges=[[0, 9]]), "outside"),
        (dict(edges=[[1, 1]]), "itself"),
        (dict(measurements=[[np.nan, 0, 0]]), "finite poses"),
        (dict(information=np.zeros((2, 3, 3))), "3x3"),
        (dict(information=-np.eye(3)[None]), "semi-definite"),
        (dict(robust=[True, False]), "one flag per edge"),
        (dict(fixed=5), "fixed"),
        (dict(robust_scale=0.0), "robust_scale"),
        (dict(iterations=0), "iterations"),
        (dict(edges=[[0.5, 1.0]]), "integer pairs"),
    ],
)
def test_bad_graphs_are_refused(change, message):
    graph = dict(
        poses=np.zeros((3, 3)),
        edges=[[0, 1]],
        measurements=[[1.0, 0.0, 0.0]],
        information=np.eye(3)[None],
    )
    graph.update(change)
    with pytest.raises(ValueError, match=message):
        optimize_pose_graph(**graph)


def test_diagonal_information_of_one_or_many_measurements():
    one = diagonal_information(0.02, 0.01)
    np.testing.assert_allclose(one, np.diag([2500.0, 2500.0, 10000.0]))
    many = diagonal_information([0.1, 0.5], 0.1)
    assert many.shape == (2, 3, 3)
    np.testing.assert_allclose(many[:, 0, 0], [100.0, 4.0])
    np.testing.assert_allclose(many[:, 2, 2], 100.0)
    np.testing.assert_array_equal(many[:, 0, 1], 0.0)
