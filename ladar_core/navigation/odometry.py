"""Laser odometry: a matcher run over a sequence of scans, the motions integrated into poses.

The thesis matches each scan with the one before and adds up the motions (section 3.3.5,
eq 3.6: each body-frame translation is turned into the navigation frame by the current heading).
:func:`run_odometry` does that, and by default also

* chooses the update rate by stride or by time stamps (10 / 5 / 1 Hz in the thesis; when a scan
  is missing, the next available one is used);
* predicts each motion from the last one (constant velocity) and hands it to the matcher as the
  centre of its search windows;
* holds a *keyframe*: the reference scan stays while matches against it are good, since scans
  metres apart still match (the thesis's remark on Weiss et al.), which stops small errors from
  adding up scan after scan; a new keyframe is taken when the motion since the keyframe grows
  past a threshold or the match weakens;
* revisits old keyframes (with full-circle scanners): when a new keyframe is due, the stored
  keyframe nearest the current pose (within metres) is tried first, and when the scan matches it
  well along both axes and the match agrees with the pose so far, that keyframe is taken up again
  (and held until the motion from it grows by the keyframe span past where it was taken up) and
  the scan's pose comes from it. A run that comes back to where it has been then stops
  adding error there. It is odometry still: no pose before the current one is changed, so a pose
  can jump by up to ``revisit_correction`` when a revisit corrects it;
* compensates the in-scan motion of spinning scanners (:func:`ladar_core.prep.deskew.deskew`) with
  each scan's own velocity, estimated by a previous pass over the sequence;
* skips unusable matches and counts them by kind of failure: the scan gets the predicted pose
  (the thesis: "the result is not appropriate to include as an update"); when a match against the
  keyframe fails, the previous scan is tried instead and, if that works, becomes the keyframe, so
  that a run of failures cannot leave the keyframe behind for good.
"""

from __future__ import annotations

import collections
import dataclasses
import math
import types
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ..checks import check_choice_field, check_integer_fields, check_real_fields
from ..frames import compose, relative, wrap_angle
from ..matchers.base import Matcher, MatchFailure, MatchResult, MotionPrior
from ..matchers.registry import get_matcher_spec
from ..prep.deskew import deskew
from ..prep.levelling import level_scan
from ..scan import Scan
from .names import DEFAULT_REVISIT, REVISIT_MODES

__all__ = [
    "REVISIT_MODES",
    "THESIS_SETTINGS",
    "OdometryConfig",
    "OdometryResult",
    "run_odometry",
    "select_scans",
]


THESIS_SETTINGS = types.MappingProxyType({"keyframes": False, "predict": False, "deskew_passes": 0})
"""The thesis's odometry (:meth:`OdometryConfig.for_matcher` ``("thesis")``): each scan matched
against the one before it, the search centred on zero motion, no in-scan motion compensation."""


@dataclasses.dataclass(frozen=True)
class OdometryConfig:
    """How :func:`run_odometry` walks the sequence.

    Attributes
    ----------
    stride : int, optional
        Use every ``stride``-th scan.
    rate : float, optional
        Use scans at this rate (Hz) chosen by their time stamps (exclusive with ``stride``).
    keyframes : bool
        Hold the reference scan while matches against it are good (False: always match against
        the previous scan, as the thesis).
    keyframe_translation : float
        Motion since the keyframe (metres) that starts a new keyframe.
    keyframe_rotation_deg : float
        Turn since the keyframe (degrees) that starts a new keyframe.
    keyframe_quality : float
        A match quality below this starts a new keyframe.
    revisit : {"full-turn", "always", "never"}
        When a new keyframe is due, first try the stored keyframe nearest the current pose
        (needs ``keyframes``): with scanners whose scans close the full circle only (they see
        the same walls from any heading nearby), with every scanner, or not at all. A
        half-circle scanner sees different walls from the same place at another heading, so by
        default it does not revisit (chapter 11 of the book measures the choice on the public
        logs).
    revisit_radius : float
        Largest distance, metres, between the current pose and a stored keyframe's to try it.
    revisit_rotation_deg : float
        Largest heading difference, degrees, to try a stored keyframe, for scanners that see less
        than the full circle (a full-circle scan sees the same walls at any heading).
    revisit_correction : float
        Largest change of the current position, metres, that a revisit may make: a match that
        moves the pose further than this disagrees with the odometry so far and is not used.
    revisit_correction_deg : float
        The same for the heading, degrees.
    revisit_loop_factor : float
        A stored keyframe is tried only when the path travelled since it was taken is at least
        this many times its distance (2, say: only on a way back to it, not the keyframe just
        left behind on a straight way out). With 0, any stored keyframe: one metres behind is
        held again while it still matches, which cuts the links in the chain of keyframes; on
        the simulated flights that lowered the drift more than the longer matches cost.
    predict : bool
        Centre the matcher's search on a constant-velocity prediction, the last step (False: on
        zero motion). The step is not scaled by the time stamps: real logs' stamps jitter and
        step backwards (the Intel log), and scaling by them made its matches worse.
    prediction_steps : int
        The constant velocity is the median, per component, of the last this many steps (1: the
        last step alone): one wrong step, a match that jumped, is then not extrapolated into the
        next match's search and into a degenerate axis that the prediction holds.
    prediction_sigma : float
        Standard deviation of the constant-velocity prediction's translation, metres per axis:
        matchers that weigh candidate motions (the histogram matcher) prefer the peak nearest the
        prediction by this Gaussian, so that a hallway's next door does not win (``inf``: no
        preference; not used without ``predict``).
    prediction_sigma_rotation_deg : float
        The same for the rotation, degrees.
    rotation_window_deg : float, optional
        Rotation search half-width handed to the matcher with the prior (a maximum turn between
        two matched scans); None leaves the matcher's own setting.
    deskew_passes : int
        Compensate in-scan motion in this many further passes over the whole sequence: after a
        first pass on the scans as they are, each pass compensates every scan with the velocity of
        its own acquisition (the step from it to the next scan, as the previous pass estimated
        it) and matches again. Each pass costs one more matching of the sequence; 0 disables it.
        Causal compensation (with the previous step's velocity) is not offered: it feeds its own
        errors back and oscillates. Scans with ``scan_period = 0`` (CARMEN logs do not record it)
        need none and get one pass.
    """

    stride: int | None = None
    rate: float | None = None
    keyframes: bool = True
    keyframe_translation: float = 0.3
    keyframe_rotation_deg: float = 10.0
    keyframe_quality: float = 0.3
    revisit: str = DEFAULT_REVISIT
    revisit_radius: float = 3.0
    revisit_rotation_deg: float = 10.0
    revisit_correction: float = 0.1
    revisit_correction_deg: float = 2.0
    revisit_loop_factor: float = 0.0
    predict: bool = True
    prediction_steps: int = 2
    prediction_sigma: float = 0.2
    prediction_sigma_rotation_deg: float = 5.0
    rotation_window_deg: float | None = None
    deskew_passes: int = 2

    @classmethod
    def for_matcher(cls, name: str, **overrides: Any) -> OdometryConfig:
        """The odometry a matcher runs with: :data:`THESIS_SETTINGS` for ``thesis`` (the thesis's
        odometry), the defaults for the others; then ``overrides`` (fields, e.g. ``rate=5``).

        The one place that says how each matcher's odometry is set up: the ``ladar odometry``
        command, :class:`ladar_core.evaluation.experiments.Trial` and the book use it.

        Raises
        ------
        KeyError
            Naming the known matchers when ``name`` is not one of them.
        ValueError
            On an override that is not a field, or a value out of range.
        """
        base = THESIS_SETTINGS if get_matcher_spec(name).name == "thesis" else {}
        unknown = sorted(set(overrides) - {f.name for f in dataclasses.fields(cls)})
        if unknown:
            raise ValueError(f"OdometryConfig has no setting {', '.join(map(repr, unknown))}")
        return cls(**{**base, **overrides})

    def __post_init__(self):
        if self.stride is not None and self.rate is not None:
            raise ValueError("Expected either a stride or a rate, not both")
        check_integer_fields(self, ("stride",), low=1, optional=True)
        check_real_fields(self, ("rate",), low=0.0, low_open=True, optional=True)
        # Limits that inf switches off (a motion that never starts a keyframe, a prediction
        # with no preference, a revisit at any distance).
        limits = (
            "keyframe_translation",
            "keyframe_rotation_deg",
            "revisit_rotation_deg",
            "revisit_correction",
            "revisit_correction_deg",
            "prediction_sigma",
            "prediction_sigma_rotation_deg",
        )
        check_real_fields(self, limits, low=0.0, low_open=True, infinite=True)
        check_real_fields(self, ("revisit_radius", "revisit_loop_factor"), low=0.0, infinite=True)
        check_real_fields(self, ("keyframe_quality",), low=0.0, high=1.0)
        check_real_fields(
            self, ("rotation_window_deg",), low=0.0, low_open=True, infinite=True, optional=True
        )
        check_integer_fields(self, ("prediction_steps",), low=1, high=50)
        check_choice_field(self, "revisit", REVISIT_MODES)
        check_integer_fields(self, ("deskew_passes",), low=0, high=5)


@dataclasses.dataclass(frozen=True, eq=False)
class OdometryResult:
    """Poses estimated for the scans used.

    Attributes
    ----------
    indices : numpy.ndarray, shape (K,)
        Indices of the scans used, in the input sequence.
    times : numpy.ndarray, shape (K,)
        Their time stamps, seconds.
    poses : numpy.ndarray, shape (K, 3)
        Vehicle poses ``(x, y, psi)`` relative to the first scan used (the identity).
    usable : numpy.ndarray, shape (K,)
        Whether each scan's pose came from a usable match (the first scan: True).
    keyframe : numpy.ndarray, shape (K,)
        Whether each scan became a reference.
    revisited : numpy.ndarray, shape (K,)
        Whether each scan's pose came from a revisited keyframe (its step from the scan before
        then includes the revisit's correction).
    results : tuple of MatchResult or None
        The match behind each pose (None for the first scan).
    failures : collections.Counter of MatchFailure
        How many of the scans' matches were unusable, by kind of failure (the matches in
        ``results`` say why in words).
    references : numpy.ndarray of int, shape (K,)
        For each used scan, the position (in ``indices``) of the scan its match in ``results``
        was made against: the keyframe, the scan before (a rescue) or a revisited keyframe; -1
        for the first scan. ``results[k].pose`` estimates the motion from scan
        ``references[k]`` to scan ``k``.
    """

    indices: np.ndarray
    times: np.ndarray
    poses: np.ndarray
    usable: np.ndarray
    keyframe: np.ndarray
    revisited: np.ndarray
    results: tuple
    failures: collections.Counter[MatchFailure]
    references: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0, dtype=int))

    @property
    def n_unusable(self) -> int:
        """Number of scans whose match was unusable."""
        return int(np.count_nonzero(~self.usable))

    @property
    def n_degenerate(self) -> int:
        """Number of usable matches flagged degenerate along an axis."""
        return sum(1 for r in self.results if r is not None and r.usable and r.degenerate)

    def scan_velocities(self) -> np.ndarray:
        """Each used scan's velocity during its own acquisition, shape (K, 3): the step to the
        next used scan over the time between them, ``(vx, vy, omega)`` in the scan's frame, m/s
        and rad/s (the last scan keeps the one before; a step stamped less than half the typical
        interval after the one before, as after a time stamp that stepped back, counts the
        typical interval: it would make a jitter of the clock a huge speed). What
        :func:`ladar_core.prep.deskew.deskew` needs."""
        own = np.zeros((self.indices.size, 3))
        if self.indices.size > 1:
            dts = np.diff(self.times)
            typical = float(np.median(dts[dts > 0])) if np.any(dts > 0) else 1.0
            dts = np.where(dts > 0.5 * typical, dts, typical)
            own[:-1] = relative(self.poses[:-1], self.poses[1:]) / dts[:, None]
            own[-1] = own[-2]
        return own

    def poses_at_all_scans(self, n_scans: int) -> np.ndarray:
        """A pose for every scan of the input sequence, shape (n_scans, 3).

        Scans between two used scans get poses interpolated by index (heading along the shorter
        turn); scans after the last used one keep its pose.
        """
        heading = np.unwrap(self.poses[:, 2])
        every = np.arange(n_scans)
        out = np.empty((n_scans, 3))
        out[:, 0] = np.interp(every, self.indices, self.poses[:, 0])
        out[:, 1] = np.interp(every, self.indices, self.poses[:, 1])
        out[:, 2] = wrap_angle(np.interp(every, self.indices, heading))
        return out


def select_scans(times, *, stride: int | None = None, rate: float | None = None) -> np.ndarray:
    """Indices of the scans used at a stride or a rate.

    With a rate, a scan is used when at least ``1 / rate`` seconds (less a tenth of the median
    interval between scans, for jitter) have passed since the last used one; a missing scan means
    the next available one is used. Time stamps stepping backwards (real logs have them) never
    count as time passing.

    Parameters
    ----------
    times : array_like, shape (N,)
        Scan time stamps, seconds, in file order.

    Returns
    -------
    numpy.ndarray, shape (K,)
    """
    times = np.asarray(times, dtype=float)
    n = times.size
    if n == 0:
        return np.zeros(0, dtype=int)
    if rate is None:
        return np.arange(0, n, stride or 1)
    period = 1.0 / rate
    steps = np.diff(times)
    slack = 0.1 * float(np.median(steps[steps > 0])) if np.any(steps > 0) else 0.0
    clock = np.maximum.accumulate(times)
    chosen = [0]
    last = clock[0]
    while True:
        nxt = int(np.searchsorted(clock, last + period - slack, side="left"))
        if nxt >= n:
            break
        nxt = max(nxt, chosen[-1] + 1)
        if nxt >= n:
            break
        chosen.append(nxt)
        last = clock[nxt]
    return np.array(chosen)


def run_odometry(
    scans: Sequence[Scan],
    matcher: Matcher,
    config: OdometryConfig | None = None,
    *,
    ins: Any = None,
    progress: Callable[[int], None] | None = None,
) -> OdometryResult:
    """Estimate poses along a sequence of scans.

    Parameters
    ----------
    scans : sequence of Scan
        In the order they were taken (a log's file order).
    matcher : Matcher
    config : OdometryConfig, optional
    ins : object with ``interpolate(times) -> (positions, attitudes)``, optional
        An attitude source such as an INS, for instance a
        :class:`~ladar_core.sim.trajectory.Trajectory3D`: every scan is levelled with its roll and
        pitch at each beam's time (:func:`ladar_core.prep.levelling.level_scan`, the thesis's
        remedy for
        eq 3.7) before it is matched.
    progress : callable, optional
        Called with the number of scans done after each one (for a progress bar).

    Returns
    -------
    OdometryResult

    Raises
    ------
    ValueError
        If there are no scans.
    """
    config = config or OdometryConfig()
    if len(scans) == 0:
        raise ValueError("Expected at least one scan")
    times = np.array([s.time for s in scans])
    indices = select_scans(times, stride=config.stride, rate=config.rate)
    if ins is not None:
        scans = _Levelled(scans, ins)
    spinning = any(scans[i].scan_period > 0 for i in indices)
    passes = 1 + (config.deskew_passes if spinning else 0)
    velocity = None
    for n in range(passes):
        # Keyframes are revisited in the last pass only: a revisit's correction is no motion of
        # the scanner and would spoil the velocities that compensate the next pass's scans.
        last = n == passes - 1
        revisit = last and config.keyframes and _revisits(config.revisit, scans[indices[0]])
        report = progress if n == 0 else None
        result = _single_pass(scans, indices, times, matcher, config, velocity, report, revisit)
        velocity = None if last else result.scan_velocities()
    return result


class _Levelled:
    """The scans of a sequence, each levelled with an attitude source's roll and pitch when it is
    first asked for (and remembered: a scan is matched more than once)."""

    def __init__(self, scans, ins):
        self._scans, self._ins, self._done = scans, ins, {}

    def __len__(self) -> int:
        return len(self._scans)

    def __getitem__(self, index: int) -> Scan:
        index = int(index)
        if index not in self._done:
            scan = self._scans[index]
            _, attitudes = self._ins.interpolate(scan.beam_times)
            self._done[index] = level_scan(scan, attitudes[:, 0], attitudes[:, 1])
        return self._done[index]


def _revisits(mode: str, scan: Scan) -> bool:
    """Whether the ``revisit`` mode revisits keyframes of scans like ``scan``."""
    return mode == "always" or (mode == "full-turn" and scan.is_full_turn)


def _single_pass(scans, indices, times, matcher, config, scan_velocity, progress, revisits):
    """One walk over the scans, each compensated with ``scan_velocity`` (K, 3) if given, with
    keyframes revisited if ``revisits``."""
    poses = np.zeros((indices.size, 3))
    usable = np.ones(indices.size, dtype=bool)
    keyframe = np.zeros(indices.size, dtype=bool)
    keyframe[0] = True
    revisited = np.zeros(indices.size, dtype=bool)
    travelled = 0.0  # path length from the first scan to the last one done, metres
    results: list[MatchResult | None] = [None]
    references = np.full(indices.size, -1, dtype=int)
    failures: collections.Counter[MatchFailure] = collections.Counter()

    def prepared(k: int) -> Scan:
        raw = scans[indices[k]]
        return raw if scan_velocity is None else deskew(raw, scan_velocity[k])

    stored = _Keyframes(indices.size)
    key_id = stored.add(prepared(0), poses[0], travelled, 0)
    # How far the keyframe already was when it was taken (up again): a revisited keyframe is
    # renewed once the motion grows past that by the keyframe span, not at once.
    key_reach, key_turn = 0.0, 0.0
    previous_scan = stored.scans[key_id]
    max_turn = None if previous_scan.is_full_turn else math.radians(config.revisit_rotation_deg)
    recent_steps = collections.deque([np.zeros(3)], maxlen=config.prediction_steps)
    rotation_window = (
        math.pi if config.rotation_window_deg is None else math.radians(config.rotation_window_deg)
    )
    sigmas = {}
    if config.predict:
        sigmas = {
            "translation_sigma": config.prediction_sigma,
            "rotation_sigma": math.radians(config.prediction_sigma_rotation_deg),
        }
    if progress is not None:
        progress(1)
    for k in range(1, indices.size):
        scan = prepared(k)
        step = _median_step(recent_steps) if config.predict else np.zeros(3)
        predicted = compose(poses[k - 1], step)
        key_scan, key_pose = stored.scans[key_id], stored.poses[key_id]
        prior = MotionPrior(
            pose=relative(key_pose, predicted), rotation_window=rotation_window, **sigmas
        )
        result = matcher.match(key_scan, scan, prior)
        references[k] = stored.positions[key_id]
        if not result.usable:
            # Rescues, matched against the previous scan (which then becomes the keyframe):
            # first with the same prediction (the keyframe may just be too far behind), then
            # with no motion predicted (the prediction itself may be what is wrong: a bad step
            # extrapolated). A degenerate second rescue would hold its free direction at zero
            # motion, so it is no rescue.
            rescues = []
            if config.keyframes and key_scan is not previous_scan:
                step_prior = MotionPrior(
                    pose=relative(poses[k - 1], predicted),
                    rotation_window=rotation_window,
                    **sigmas,
                )
                rescues.append((step_prior, True))
            if config.predict and np.any(step):
                zero_prior = MotionPrior(pose=np.zeros(3), rotation_window=rotation_window)
                rescues.append((zero_prior, False))
            for rescue_prior, degenerate_allowed in rescues:
                rescue = matcher.match(previous_scan, scan, rescue_prior)
                if rescue.usable and (degenerate_allowed or not rescue.degenerate):
                    if key_scan is not previous_scan:  # else it is stored already
                        key_id = stored.add(previous_scan, poses[k - 1], travelled, k - 1)
                        key_pose = stored.poses[key_id]
                        key_reach, key_turn = 0.0, 0.0
                        keyframe[k - 1] = True
                    result = rescue
                    references[k] = k - 1
                    break
        results.append(result)
        if result.usable:
            poses[k] = compose(key_pose, result.pose)
            matched_step = relative(poses[k - 1], poses[k])
            travelled += math.hypot(matched_step[0], matched_step[1])
            motion = result.pose
            renew = (
                not config.keyframes
                or math.hypot(motion[0], motion[1]) > key_reach + config.keyframe_translation
                or abs(motion[2]) > key_turn + math.radians(config.keyframe_rotation_deg)
                or result.quality < config.keyframe_quality
            )
            revisit = None
            if renew and revisits:
                revisit = _revisit(
                    matcher, stored, key_id, scan, poses[k], travelled, config, max_turn, sigmas
                )
            if revisit is not None:
                key_id, result = revisit
                revisited[k] = True
                key_reach, key_turn = (
                    math.hypot(result.pose[0], result.pose[1]),
                    abs(result.pose[2]),
                )
                poses[k] = compose(stored.poses[key_id], result.pose)
                results[-1] = result
                references[k] = stored.positions[key_id]
            elif renew:
                key_id = stored.add(scan, poses[k], travelled, k)
                key_reach, key_turn = 0.0, 0.0
                keyframe[k] = True
        else:
            poses[k] = predicted
            usable[k] = False
            failures[result.failure] += 1
            travelled += math.hypot(step[0], step[1])
        # The step as matched, without a revisit's correction: a correction is not motion and
        # must not be extrapolated into the next prediction.
        recent_steps.append(matched_step if result.usable else relative(poses[k - 1], poses[k]))
        previous_scan = scan
        if progress is not None:
            progress(k + 1)
    return OdometryResult(
        indices=indices,
        times=times[indices],
        poses=poses,
        usable=usable,
        keyframe=keyframe,
        revisited=revisited,
        results=tuple(results),
        failures=failures,
        references=references,
    )


class _Keyframes:
    """The keyframes of one pass with their poses, for revisits (capacity: the scans used)."""

    def __init__(self, capacity: int):
        self.scans: list[Scan] = []
        self.positions: list[int] = []
        self.poses = np.empty((capacity, 3))
        self.travelled = np.empty(capacity)

    def add(self, scan: Scan, pose: np.ndarray, travelled: float, position: int) -> int:
        """Store a keyframe, the scan at ``position`` of the scans used, with the path length
        travelled when it was taken; its number."""
        self.poses[len(self.scans)] = pose
        self.travelled[len(self.scans)] = travelled
        self.positions.append(position)
        self.scans.append(scan)
        return len(self.scans) - 1

    def nearest(self, pose, travelled, exclude, radius, max_turn, loop_factor):
        """The stored keyframe nearest ``pose`` within ``radius`` metres (and ``max_turn``
        radians of heading if given), other than ``exclude``, to which the path travelled since
        is at least ``loop_factor`` times the distance; None if there is none."""
        n = len(self.scans)
        poses = self.poses[:n]
        distance = np.hypot(poses[:, 0] - pose[0], poses[:, 1] - pose[1])
        near = (distance <= radius) & (travelled - self.travelled[:n] >= loop_factor * distance)
        if max_turn is not None:
            near &= np.abs(wrap_angle(poses[:, 2] - pose[2])) <= max_turn
        near[exclude] = False
        if not near.any():
            return None
        return int(np.flatnonzero(near)[np.argmin(distance[near])])


def _revisit(matcher, stored, key_id, scan, pose, travelled, config, max_turn, sigmas):
    """Match ``scan`` against the stored keyframe nearest its ``pose``: ``(keyframe number,
    result)`` when the match is usable, well defined along both axes, good enough to hold a
    keyframe, and moves the pose by no more than the revisit limits; None otherwise."""
    candidate = stored.nearest(
        pose, travelled, key_id, config.revisit_radius, max_turn, config.revisit_loop_factor
    )
    if candidate is None:
        return None
    candidate_pose = stored.poses[candidate]
    prior = MotionPrior(
        pose=relative(candidate_pose, pose),
        rotation_window=math.radians(config.revisit_correction_deg),
        **sigmas,
    )
    result = matcher.match(stored.scans[candidate], scan, prior)
    if not result.usable or result.degenerate or result.quality < config.keyframe_quality:
        return None
    correction = relative(pose, compose(candidate_pose, result.pose))
    moved = math.hypot(correction[0], correction[1])
    if moved > config.revisit_correction or abs(correction[2]) > math.radians(
        config.revisit_correction_deg
    ):
        return None
    return candidate, result


def _median_step(steps) -> np.ndarray:
    """Per-component median of the recent steps (the step itself when there is one)."""
    if len(steps) == 1:
        return steps[0]
    return np.median(np.array(steps), axis=0)
