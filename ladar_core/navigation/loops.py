"""Loop closure: places seen before found again, and the odometry corrected by a pose graph.

Scan-to-scan odometry keeps a small error per step, and on a long run it adds up: on the Intel
log the heading drifts by tens of degrees, so a place seen again is metres from where the
odometry puts it. :func:`close_loops` corrects a finished odometry run (offline):

1. *Nodes.* A scan becomes a node when the odometry has moved ``node_translation`` or turned
   ``node_rotation_deg`` since the last node. A spinning scanner's node scans are compensated
   for the motion during the sweep with the odometry's own velocities, as the odometry does.
2. *Candidates, by appearance.* Each node gets a descriptor that does not depend on the pose:
   the histogram of its ranges. Among the older nodes at least ``min_travel`` metres of path
   back, and within a radius that grows with that path (the odometry's error grows with it),
   the ``candidates`` with the nearest descriptors are matched.
3. *Matches, without a prior.* The histogram matcher searches the whole circle for the rotation
   and its full translation window, so a loop is found however far the odometry has drifted
   within those bounds. A match counts as a loop hypothesis when it is usable, not degenerate,
   its inlier share is at least ``min_quality``, and its turn differs from the odometry's by no
   more than a bound that also grows with the path.
4. *Consistency.* A hypothesis is kept when another one between nearby nodes agrees with it
   through the odometry (single wrong matches seldom agree with a neighbour's).
5. *Pose graph.* Odometry steps and kept loops become edges of a pose graph
   (:mod:`ladar_core.navigation.posegraph`). A step keeps only ``weak_step_share`` of its
   information
   along an axis its matches flagged degenerate, and along every axis when one of them was
   unusable: where the odometry itself was unsure, the loops may move it most. Loops are
   robust edges, and the graph is solved with a
   falling robust scale, so that loops the rest of the graph does not support lose their
   weight. Every scan's pose follows its node.
6. *Another round.* The search runs again around the corrected poses, with bounds that grow
   five times slower (the corrected poses have drifted less), matching only node pairs not
   tried before; the new hypotheses join the old ones and the graph is solved again. Loops
   that were out of reach, or not among the nearest descriptors in a wide search, are found
   then.

What changes is the error over long spans. The short-span error stays close to the odometry's
but grows a little: each loop holds its node with its own match error.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Iterable, Sequence

import numpy as np

from ..checks import check_integer_fields, check_real_fields, expected, is_real
from ..frames import compose, inverse, relative, wrap_angle
from ..matchers import make_matcher
from ..matchers.base import Matcher, MotionPrior
from ..prep.deskew import deskew
from ..scan import Scan
from .odometry import OdometryResult
from .posegraph import GraphSolution, diagonal_information, optimize_pose_graph

__all__ = ["LoopClosureConfig", "LoopClosureResult", "close_loops", "range_descriptor"]


@dataclasses.dataclass(frozen=True)
class LoopClosureConfig:
    """Settings of :func:`close_loops`.

    Attributes
    ----------
    node_translation, node_rotation_deg : float
        Odometry motion (metres, degrees) since the last node that makes a scan a node.
    min_travel : float
        Path length, metres, between two nodes before a loop between them is looked for.
    candidates : int
        Older nodes matched per node (those with the nearest descriptors).
    search_radius, radius_growth : float
        A candidate must lie within ``search_radius + radius_growth * path`` metres of the node
        in the odometry, ``path`` being the path length between them.
    turn_bound_deg, turn_growth_deg : float
        A loop's turn may differ from the odometry's by ``turn_bound_deg + turn_growth_deg *
        path`` degrees at most.
    min_quality : float
        Least inlier share of a loop match.
    loop_window : float
        Period, metres, of the loop matcher's distance histograms: it searches translations
        within half of it either way, and a true offset longer than that is folded back into
        it (the histogram matcher's ``window``).
    rounds : int
        Searches for loops. After the first, the graph is solved and the next search looks
        around the corrected poses, with the growth of both bounds scaled by
        ``later_round_growth``; node pairs are matched once.
    later_round_growth : float
        That scale (the corrected poses have drifted less than the odometry).
    consistency_window : int
        Two hypotheses check each other when both of their nodes are this many nodes apart at
        most. They agree when the one, carried through the odometry between their nodes,
        predicts the other within the two tolerances below, which grow with that path.
    consistency_tolerance, consistency_tolerance_per_metre : float
        The translation tolerance, metres: a constant and a share of the path between the two
        hypotheses' nodes (metres per metre).
    consistency_tolerance_rotation_deg, consistency_tolerance_rotation_per_metre_deg : float
        The heading tolerance, degrees, and degrees per metre of that path.
    min_partners : int
        Agreeing neighbours a hypothesis needs to be kept (0 keeps every hypothesis).
    odometry_sigma, odometry_sigma_per_metre : float
        Standard deviation, metres, of an odometry edge's translation: a constant and a part
        that grows with the step's length.
    odometry_sigma_rotation_deg, odometry_sigma_rotation_per_metre_deg : float
        The same for its heading, degrees (and degrees per metre).
    odometry_sigma_rotation_per_turn : float
        A part of the heading's standard deviation proportional to the step's turn.
    weak_step_share : float
        Share of its information an odometry step keeps along an axis that one of its matches
        flagged degenerate (along a corridor), and along every axis when one of its matches was
        unusable: the loops may then move it there more freely.
    loop_sigma, loop_sigma_rotation_deg : float
        Standard deviation of a loop edge (metres, degrees).
    robust_scales : tuple of float
        The falling sequence of robust scales (squared errors) the graph is solved with.
    descriptor_bins : int
        Bins of the range histogram between 0 and ``descriptor_max_range`` metres.
    descriptor_max_range : float
        Ranges beyond this (metres) do not enter the descriptor.
    """

    node_translation: float = 0.3
    node_rotation_deg: float = 10.0
    min_travel: float = 5.0
    candidates: int = 5
    search_radius: float = 2.0
    radius_growth: float = 0.25
    turn_bound_deg: float = 10.0
    turn_growth_deg: float = 0.3
    min_quality: float = 0.7
    loop_window: float = 8.0
    rounds: int = 2
    later_round_growth: float = 0.2
    consistency_window: int = 10
    consistency_tolerance: float = 0.1
    consistency_tolerance_per_metre: float = 0.02
    consistency_tolerance_rotation_deg: float = 1.0
    consistency_tolerance_rotation_per_metre_deg: float = 0.5
    min_partners: int = 1
    odometry_sigma: float = 0.01
    odometry_sigma_per_metre: float = 0.02
    odometry_sigma_rotation_deg: float = 0.2
    odometry_sigma_rotation_per_metre_deg: float = 0.5
    odometry_sigma_rotation_per_turn: float = 0.02
    weak_step_share: float = 0.1
    loop_sigma: float = 0.05
    loop_sigma_rotation_deg: float = 1.0
    robust_scales: tuple = (1e6, 1e4, 1e3, 100.0, 10.0)
    descriptor_bins: int = 40
    descriptor_max_range: float = 10.0

    def __post_init__(self):
        check_integer_fields(
            self, ("candidates", "rounds", "consistency_window", "descriptor_bins"), low=1
        )
        check_integer_fields(self, ("min_partners",), low=0)
        positive = (
            "node_translation",
            "node_rotation_deg",
            "search_radius",
            "turn_bound_deg",
            "odometry_sigma",
            "odometry_sigma_rotation_deg",
            "weak_step_share",
            "loop_sigma",
            "loop_sigma_rotation_deg",
            "loop_window",
            "descriptor_max_range",
            "consistency_tolerance",
            "consistency_tolerance_rotation_deg",
        )
        non_negative = (
            "min_travel",
            "radius_growth",
            "turn_growth_deg",
            "odometry_sigma_per_metre",
            "odometry_sigma_rotation_per_metre_deg",
            "odometry_sigma_rotation_per_turn",
            "later_round_growth",
            "consistency_tolerance_per_metre",
            "consistency_tolerance_rotation_per_metre_deg",
        )
        check_real_fields(self, positive, low=0.0, low_open=True)
        check_real_fields(self, non_negative, low=0.0)
        check_real_fields(self, ("weak_step_share",), low=0.0, high=1.0, low_open=True)
        check_real_fields(self, ("min_quality",), low=0.0, high=1.0)
        scales = self.robust_scales
        if (
            isinstance(scales, str)
            or not isinstance(scales, Iterable)
            or not tuple(scales)
            or not all(is_real(scale) and scale > 0 for scale in tuple(scales))
        ):
            raise expected("LoopClosureConfig.robust_scales", "positive numbers", scales)


@dataclasses.dataclass(frozen=True, eq=False)
class LoopClosureResult:
    """The odometry corrected by :func:`close_loops`.

    Attributes
    ----------
    poses : numpy.ndarray, shape (K, 3)
        Corrected poses of the odometry's scans (same order as ``OdometryResult.poses``).
    nodes : numpy.ndarray of int, shape (N,)
        Positions of the graph's nodes in the odometry's scans.
    loops : numpy.ndarray of int, shape (L, 2)
        Node pairs ``(i, j)`` of the loops kept, ``i`` the older.
    loop_motions : numpy.ndarray, shape (L, 3)
        The matched motion of each kept loop, in node ``i``'s frame.
    loop_weights : numpy.ndarray, shape (L,)
        Each kept loop's robust weight in the solved graph (near 0: the graph rejected it).
    tried : int
        Loop matches run.
    hypotheses : int
        Matches that passed the quality and turn checks.
    graph : GraphSolution or None
        The solved pose graph (None when no loop was kept and the odometry stands).
    """

    poses: np.ndarray
    nodes: np.ndarray
    loops: np.ndarray
    loop_motions: np.ndarray
    loop_weights: np.ndarray
    tried: int
    hypotheses: int
    graph: GraphSolution | None

    @property
    def n_loops(self) -> int:
        """Loops kept and trusted by the graph (robust weight at least 0.5)."""
        return int(np.count_nonzero(self.loop_weights >= 0.5))


def range_descriptor(scan: Scan, bins: int = 40, max_range: float = 10.0) -> np.ndarray:
    """The histogram of a scan's valid ranges, normalised to sum 1 (a pose-free signature).

    Parameters
    ----------
    scan : Scan
    bins : int
        Bins between 0 and ``max_range``.
    max_range : float
        Metres; longer ranges are left out.

    Returns
    -------
    numpy.ndarray, shape (bins,)
        All zeros for a scan with no valid range below ``max_range``.
    """
    ranges = scan.ranges[scan.valid]
    counts = np.histogram(ranges, bins=int(bins), range=(0.0, float(max_range)))[0]
    total = counts.sum()
    return counts / total if total else counts.astype(float)


def _pick_nodes(poses: np.ndarray, translation: float, rotation: float) -> np.ndarray:
    nodes = [0]
    for k in range(1, len(poses)):
        step = relative(poses[nodes[-1]], poses[k])
        if math.hypot(step[0], step[1]) >= translation or abs(step[2]) >= rotation:
            nodes.append(k)
    return np.asarray(nodes, dtype=np.int64)


def _loop_matcher(window: float) -> Matcher:
    return make_matcher(
        "histogram",
        window=window,
        max_translation=window / 2,
        min_inlier_share=0.5,
        max_rotation_deg=180.0,
    )


def _hypotheses(scans, search_poses, path, descriptors, matcher, cfg, growth, tried, progress):
    """Loop matches that pass the quality and turn checks: rows (i, j, x, y, psi, quality).

    Candidates are looked for around ``search_poses`` with the radius and turn bounds of
    ``cfg`` whose growth per metre of path is scaled by ``growth``; node pairs in ``tried`` (a
    set, updated) are not matched again.
    """
    found = []
    whole_turn = MotionPrior(
        pose=np.zeros(3), rotation_window=math.pi, translation_window=cfg.loop_window / 2
    )
    for j in range(len(search_poses)):
        if progress is not None:
            progress(j)
        older = np.flatnonzero(path[j] - path[:j] >= cfg.min_travel)
        if not older.size:
            continue
        travelled = path[j] - path[older]
        offset = np.hypot(*(search_poses[older, :2] - search_poses[j, :2]).T)
        near = offset <= cfg.search_radius + growth * cfg.radius_growth * travelled
        older, travelled = older[near], travelled[near]
        if not older.size:
            continue
        likeness = np.abs(descriptors[older] - descriptors[j]).sum(axis=1)
        order = np.argsort(likeness, kind="stable")[: cfg.candidates]
        turn_bounds = np.radians(
            cfg.turn_bound_deg + growth * cfg.turn_growth_deg * travelled[order]
        )
        for i, turn_bound in zip(older[order], turn_bounds, strict=True):
            if (i, j) in tried:
                continue
            tried.add((i, j))
            result = matcher.match(scans[i], scans[j], whole_turn)
            if not result.usable or result.degenerate or result.quality < cfg.min_quality:
                continue
            expected_turn = relative(search_poses[i], search_poses[j])[2]
            if abs(wrap_angle(result.pose[2] - expected_turn)) > turn_bound:
                continue
            found.append((i, j, *result.pose, result.quality))
    return np.asarray(found, dtype=float).reshape(-1, 6)


def _consistent(hypotheses, node_poses, path, cfg) -> np.ndarray:
    """Whether each hypothesis has enough neighbours that agree with it through the odometry."""
    first = hypotheses[:, 0].astype(np.int64)
    second = hypotheses[:, 1].astype(np.int64)
    motions = hypotheses[:, 2:5]
    partners = np.zeros(len(hypotheses), dtype=np.int64)
    every = np.arange(len(hypotheses))
    window = cfg.consistency_window
    for a in every:
        near = np.flatnonzero(
            (np.abs(first - first[a]) <= window)
            & (np.abs(second - second[a]) <= window)
            & (every != a)
        )
        if not near.size:
            continue
        back = inverse(relative(node_poses[first[a]], node_poses[first[near]]))
        ahead = relative(node_poses[second[a]], node_poses[second[near]])
        predicted = compose(compose(back, motions[a]), ahead)
        disagreement = relative(predicted, motions[near])
        apart = np.abs(path[first[near]] - path[first[a]]) + np.abs(
            path[second[near]] - path[second[a]]
        )
        agree = (
            np.hypot(disagreement[:, 0], disagreement[:, 1])
            <= cfg.consistency_tolerance + cfg.consistency_tolerance_per_metre * apart
        ) & (
            np.abs(disagreement[:, 2])
            <= np.radians(
                cfg.consistency_tolerance_rotation_deg
                + cfg.consistency_tolerance_rotation_per_metre_deg * apart
            )
        )
        partners[a] = np.count_nonzero(agree)
    return partners >= cfg.min_partners


def _weak_axes(odometry: OdometryResult, nodes: np.ndarray) -> np.ndarray:
    """Which axes (x, y, heading) of each node step the odometry's own matches left weak, shape
    (N - 1, 3): an axis a usable match in the step flagged degenerate, every axis of a step
    in which a match was unusable (the scan then got the predicted pose)."""
    per_scan = np.zeros((len(odometry.poses), 3), dtype=bool)
    for k, match in zip(range(len(per_scan)), odometry.results, strict=False):
        if match is None:
            continue
        if not match.usable:
            per_scan[k] = True
        else:
            per_scan[k, 0] = match.degenerate_x
            per_scan[k, 1] = match.degenerate_y
    counts = np.r_[np.zeros((1, 3)), np.cumsum(per_scan, axis=0)]
    return counts[nodes[1:] + 1] - counts[nodes[:-1] + 1] > 0


def _odometry_information(steps, weak, cfg) -> np.ndarray:
    length = np.hypot(steps[:, 0], steps[:, 1])
    sigma = cfg.odometry_sigma + cfg.odometry_sigma_per_metre * length
    sigma_rotation = (
        math.radians(cfg.odometry_sigma_rotation_deg)
        + math.radians(cfg.odometry_sigma_rotation_per_metre_deg) * length
        + cfg.odometry_sigma_rotation_per_turn * np.abs(steps[:, 2])
    )
    information = diagonal_information(sigma, sigma_rotation)
    diagonal = np.arange(3)
    information[:, diagonal, diagonal] *= np.where(weak, cfg.weak_step_share, 1.0)
    return information


def _count_on(progress, done, node):
    progress(done + node)


def _solve(node_poses, steps, weak, loops, cfg) -> GraphSolution:
    """The pose graph of the odometry steps and the loops (rows i, j, x, y, psi, ...), solved
    from the odometry with the falling robust scales."""
    loop_information = diagonal_information(
        cfg.loop_sigma, math.radians(cfg.loop_sigma_rotation_deg)
    )
    chain = np.c_[np.arange(len(node_poses) - 1), np.arange(1, len(node_poses))]
    edges = np.r_[chain, loops[:, :2].astype(np.int64)]
    measurements = np.r_[steps, loops[:, 2:5]]
    information = np.r_[
        _odometry_information(steps, weak, cfg),
        np.broadcast_to(loop_information, (len(loops), 3, 3)),
    ]
    robust = np.r_[np.zeros(len(steps), bool), np.ones(len(loops), bool)]
    estimate = node_poses
    for scale in cfg.robust_scales:
        graph = optimize_pose_graph(
            estimate, edges, measurements, information, robust=robust, robust_scale=float(scale)
        )
        estimate = graph.poses
    return graph


def close_loops(
    scans: Sequence[Scan],
    odometry: OdometryResult,
    config: LoopClosureConfig | None = None,
    *,
    matcher: Matcher | None = None,
    progress: Callable[[int], None] | None = None,
) -> LoopClosureResult:
    """Correct a finished odometry run with the loops found in it.

    Parameters
    ----------
    scans : sequence of Scan
        The sequence the odometry ran on (``odometry.indices`` point into it).
    odometry : OdometryResult
        From :func:`ladar_core.navigation.odometry.run_odometry`.
    config : LoopClosureConfig, optional
    matcher : Matcher, optional
        Matches loop candidates; by default the histogram matcher with the whole circle as
        rotation window and a 50 % least inlier share (the odometry's own matcher works with a
        prior and would miss loops after drift).
    progress : callable, optional
        Called with a count that grows by one per node searched, over all rounds.

    Returns
    -------
    LoopClosureResult

    Raises
    ------
    ValueError
        When ``odometry`` does not fit ``scans`` (an index outside the sequence), used no
        scan, or has poses that are not finite or not one per scan used.
    """
    cfg = config or LoopClosureConfig()
    indices = np.asarray(odometry.indices)
    if indices.size and (indices.min() < 0 or indices.max() >= len(scans)):
        raise ValueError(
            f"the odometry uses scan indices up to {indices.max()}, "
            f"but the sequence has {len(scans)} scans"
        )
    poses = np.asarray(odometry.poses, dtype=float)
    if poses.shape != (indices.size, 3) or not np.isfinite(poses).all():
        raise ValueError(
            f"the odometry must hold one finite pose per scan used ({indices.size}), "
            f"got poses of shape {poses.shape}"
        )
    if not indices.size:
        raise ValueError("the odometry used no scan")
    nodes = _pick_nodes(poses, cfg.node_translation, math.radians(cfg.node_rotation_deg))
    node_poses = poses[nodes]
    steps = relative(node_poses[:-1], node_poses[1:])
    path = np.r_[0.0, np.cumsum(np.hypot(steps[:, 0], steps[:, 1]))]
    weak = _weak_axes(odometry, nodes)
    velocities = odometry.scan_velocities()
    node_scans = [deskew(scans[int(indices[k])], velocities[k]) for k in nodes]
    descriptors = np.array(
        [range_descriptor(s, cfg.descriptor_bins, cfg.descriptor_max_range) for s in node_scans]
    ).reshape(len(nodes), cfg.descriptor_bins)
    matcher = matcher or _loop_matcher(cfg.loop_window)
    tried: set = set()
    hypotheses = np.zeros((0, 6))
    estimate, graph = node_poses, None
    for round_number in range(cfg.rounds):
        if round_number and graph is None:
            break
        growth = 1.0 if round_number == 0 else cfg.later_round_growth
        done = round_number * len(nodes)
        step_done = None if progress is None else functools.partial(_count_on, progress, done)
        found = _hypotheses(
            node_scans, estimate, path, descriptors, matcher, cfg, growth, tried, step_done
        )
        if round_number and not len(found):
            break
        hypotheses = np.r_[hypotheses, found]
        kept = hypotheses[_consistent(hypotheses, node_poses, path, cfg)]
        if not len(kept):
            continue
        graph = _solve(node_poses, steps, weak, kept, cfg)
        estimate = graph.poses
    if graph is None:
        return LoopClosureResult(
            poses=poses.copy(),
            nodes=nodes,
            loops=np.zeros((0, 2), dtype=np.int64),
            loop_motions=np.zeros((0, 3)),
            loop_weights=np.zeros(0),
            tried=len(tried),
            hypotheses=len(hypotheses),
            graph=None,
        )
    owner = np.searchsorted(nodes, np.arange(len(poses)), side="right") - 1
    corrected = compose(estimate[owner], relative(node_poses[owner], poses))
    return LoopClosureResult(
        poses=corrected,
        nodes=nodes,
        loops=kept[:, :2].astype(np.int64),
        loop_motions=kept[:, 2:5],
        loop_weights=graph.weights[len(steps) :],
        tried=len(tried),
        hypotheses=len(hypotheses),
        graph=graph,
    )
