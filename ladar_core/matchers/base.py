"""The matcher interface: ``match(reference, current, prior=None) -> MatchResult``.

A matcher estimates the rigid motion of the vehicle between two scans: the pose of the vehicle at
the current scan expressed in its frame at the reference scan (``reference_from_current``,
see :mod:`ladar_core.frames`). Matchers work on the scanner's points; :class:`Matcher` turns the
scanner's motion into the vehicle's with the scans' ``sensor_pose`` (mounting), so a scanner
mounted off the vehicle's origin gives the vehicle's motion.

Every matcher answers; none raises on bad scans. A match that cannot be trusted — too few valid
points, no single correlation maximum, a refinement that did not converge — comes back with
``usable=False``, its kind of failure as a :class:`MatchFailure` (to count like failures
together) and the reason in words (for people).
"""

from __future__ import annotations

import abc
import collections
import dataclasses
import enum
import math
from typing import TYPE_CHECKING

import numpy as np

from ..frames import check_poses, compose, inverse
from ..scan import Scan

if TYPE_CHECKING:
    from .diagnostics import Diagnostics

__all__ = ["MatchFailure", "MatchResult", "Matcher", "MotionPrior", "as_prior", "configured"]


class MatchFailure(enum.StrEnum):
    """Why a match is unusable: one member per kind of failure, whatever its numbers.

    The member's value is a short name for summaries (``"refinement-not-converged"``);
    :attr:`MatchResult.reason` says the same in words, with the numbers of the case.

    Attributes
    ----------
    NOT_A_SCAN
        A scan given is no :class:`~ladar_core.scan.Scan` (every matcher).
    TOO_FEW_POINTS
        A scan has fewer valid returns than the matcher's ``min_points`` (every matcher).
    INVALID_PRIOR
        The prior is no :class:`MotionPrior` and no valid pose (every matcher).
    TOO_FEW_LINE_POINTS
        Too few of a scan's points lie on lines: less line weight than ``min_axis_support``
        (``histogram``), fewer than ``min_points`` line points (``icp``, ``icp-point``).
    TOO_FEW_LINES
        A scan has fewer lines than ``min_lines`` (``lines``).
    TIED_ROTATION
        The angle correlation has more than one equal maximum: no single rotation (``thesis``).
    TIED_TRANSLATION
        A distance correlation (along x or y of the aligned frame) has more than one equal
        maximum: no single translation (``thesis``).
    FLAT_ROTATION
        The direction histograms correlate to nothing within the rotation window: no rotation
        peak at all (``histogram``).
    OUTSIDE_SEARCH_WINDOW
        No line of one scan has a counterpart in the other within the search windows about the
        prior (``lines``); the refined match ends outside the windows searched (``histogram``).
    TOO_FEW_LINE_PAIRS
        Fewer than ``min_pairs`` current lines agree on the rotation, or stay paired in the
        refinement (``lines``).
    TOO_FEW_CORRESPONDENCES
        The point-to-line refinement kept fewer correspondences than ``min_inlier_share`` of the
        current scan's line points (``histogram``).
    NOT_CONVERGED
        The point-to-line refinement was still moving after its last iteration (``histogram``).
    SINGULAR
        The refinement's normal equations are singular: the correspondences (``histogram``) or
        the paired lines (``lines``) fix nothing.
    AMBIGUOUS
        The scans fit two different motions about equally well: the one found and the one the
        refinement reaches from the prior (``histogram``).
    LOW_FITNESS
        ICP's fitness, the share of points with a correspondence, is below ``min_fitness``
        (``icp``, ``icp-point``).
    """

    NOT_A_SCAN = "not-a-scan"
    TOO_FEW_POINTS = "too-few-points"
    INVALID_PRIOR = "invalid-prior"
    TOO_FEW_LINE_POINTS = "too-few-line-points"
    TOO_FEW_LINES = "too-few-lines"
    TIED_ROTATION = "tied-rotation-peak"
    TIED_TRANSLATION = "tied-translation-peak"
    FLAT_ROTATION = "flat-rotation-correlation"
    OUTSIDE_SEARCH_WINDOW = "outside-search-window"
    TOO_FEW_LINE_PAIRS = "too-few-line-pairs"
    TOO_FEW_CORRESPONDENCES = "too-few-correspondences"
    NOT_CONVERGED = "refinement-not-converged"
    SINGULAR = "singular-normal-equations"
    AMBIGUOUS = "ambiguous-match"
    LOW_FITNESS = "low-icp-fitness"


@dataclasses.dataclass(frozen=True)
class MotionPrior:
    """What is known of the motion before matching.

    Attributes
    ----------
    pose : numpy.ndarray, shape (3,)
        Predicted ``reference_from_current`` motion ``(x, y, psi)`` (for instance a constant
        velocity prediction, or a gyro's turn with zero translation).
    rotation_window : float
        Largest deviation of the rotation from ``pose[2]`` to search, radians (a maximum turn rate
        times the time between the scans).
    translation_window : float
        Largest deviation of the translation from ``pose[:2]`` to search, metres, per axis.
    translation_sigma : float
        Standard deviation of the prediction's translation, metres, per axis (``inf``: no
        preference within the window). A matcher that has several candidate motions weighs them
        by this Gaussian, so that a repeated structure far from the prediction (the next door
        along a hallway) does not win over the one near it.
    rotation_sigma : float
        Standard deviation of the prediction's rotation, radians (``inf``: none).
    """

    pose: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(3))
    rotation_window: float = math.pi
    translation_window: float = math.inf
    translation_sigma: float = math.inf
    rotation_sigma: float = math.inf

    def __post_init__(self):
        pose = check_poses(self.pose, "prior pose")
        if pose.shape != (3,):
            raise ValueError(f"Expected a prior pose with shape (3,), got {pose.shape}")
        if not self.rotation_window > 0 or not self.translation_window > 0:
            raise ValueError("Expected positive prior windows")
        if not self.translation_sigma > 0 or not self.rotation_sigma > 0:
            raise ValueError("Expected positive prior standard deviations")
        object.__setattr__(self, "pose", pose)


def configured(config_class, config, settings: dict, matcher: str):
    """A matcher's config: ``config`` (default ``config_class()``) with ``settings`` replaced.

    Parameters
    ----------
    config_class : dataclass type
    config : config_class or None
    settings : dict
        Field overrides.
    matcher : str
        The matcher's name, for the message.

    Raises
    ------
    ValueError
        When a setting is not a field of ``config_class`` (naming its fields), or from the
        config's own checks of the values.
    """
    known = [f.name for f in dataclasses.fields(config_class)]
    unknown = sorted(set(settings) - set(known))
    if unknown:
        raise ValueError(
            f"matcher {matcher!r} has no setting {', '.join(map(repr, unknown))}; "
            f"its settings: {', '.join(known)}"
        )
    return dataclasses.replace(config or config_class(), **settings)


def as_prior(prior) -> MotionPrior | None:
    """``None``, a :class:`MotionPrior`, or a pose ``(x, y, psi)`` (windows unbounded)."""
    if prior is None or isinstance(prior, MotionPrior):
        return prior
    return MotionPrior(pose=np.asarray(prior, dtype=float))


@dataclasses.dataclass(frozen=True)
class MatchResult:
    """The outcome of matching two scans.

    Attributes
    ----------
    pose : numpy.ndarray, shape (3,)
        ``reference_from_current`` motion of the vehicle ``(x, y, psi)``, metres and radians.
        NaN when the matcher could not estimate anything.
    usable : bool
        Whether the estimate can be trusted as an update.
    reason : str
        Why it is not usable, in words with the case's numbers ("" when it is).
    quality : float
        0 (worthless) to 1 (sharp, unambiguous match); matcher-specific, comparable within one
        matcher.
    degenerate_x, degenerate_y : bool
        The translation along the reference vehicle frame's x (y) axis is not constrained by the
        scans (a hallway along that axis): the number along it is not to be trusted.
    covariance : numpy.ndarray, shape (3, 3)
        Covariance-like uncertainty of ``pose`` (m², m·rad, rad²); infinite along degenerate
        directions, NaN when not estimated.
    diagnostics : Diagnostics or None
        The matcher's intermediate results (histograms, correlation curves) for plotting, one of
        the dataclasses of :mod:`ladar_core.matchers.diagnostics`; None when the match failed
        before the matcher's own work (a scan that is no Scan, too few valid returns, an invalid
        prior).
    failure : MatchFailure or None
        The kind of failure when the match is not usable; None when it is.

    Raises
    ------
    ValueError
        When ``failure`` is not None for a usable result, or is not a :class:`MatchFailure` for
        an unusable one.
    """

    pose: np.ndarray
    usable: bool
    reason: str = ""
    quality: float = 0.0
    degenerate_x: bool = False
    degenerate_y: bool = False
    covariance: np.ndarray = dataclasses.field(default_factory=lambda: np.full((3, 3), np.nan))
    diagnostics: Diagnostics | None = dataclasses.field(default=None, repr=False)
    failure: MatchFailure | None = None

    def __post_init__(self):
        if self.usable and self.failure is not None:
            raise ValueError(f"Expected no failure for a usable match, got {self.failure!r}")
        if not self.usable and not isinstance(self.failure, MatchFailure):
            raise ValueError(f"Expected a MatchFailure for an unusable match, got {self.failure!r}")

    @property
    def degenerate(self) -> bool:
        """True when any translation axis is unconstrained."""
        return self.degenerate_x or self.degenerate_y

    @classmethod
    def unusable(
        cls, failure: MatchFailure, reason: str, diagnostics: Diagnostics | None = None
    ) -> MatchResult:
        """An unusable result with no estimate (the pose NaN).

        Parameters
        ----------
        failure : MatchFailure
            The kind of failure.
        reason : str
            The failure in words, with the case's numbers.
        diagnostics : Diagnostics, optional
            What the matcher found up to the failure.
        """
        return cls(
            pose=np.full(3, np.nan),
            usable=False,
            reason=reason,
            diagnostics=diagnostics,
            failure=failure,
        )


def _axes_to_vehicle(result: MatchResult, mount_yaw: float) -> dict:
    """Covariance and per-axis flags turned from the reference sensor's axes to the vehicle's."""
    if mount_yaw == 0.0:
        return {}
    c, s = math.cos(mount_yaw), math.sin(mount_yaw)
    rotate = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    with np.errstate(invalid="ignore"):
        covariance = rotate @ result.covariance @ rotate.T
    quarter_turns = mount_yaw / (math.pi / 2)
    if abs(quarter_turns - round(quarter_turns)) < 1e-9:
        flags = (result.degenerate_x, result.degenerate_y)
        if round(quarter_turns) % 2:
            flags = flags[::-1]
    else:
        flags = (result.degenerate,) * 2
    return {"covariance": covariance, "degenerate_x": flags[0], "degenerate_y": flags[1]}


class Matcher(abc.ABC):
    """Base class: subclasses implement :meth:`match_points` on the scanner's frame.

    Attributes
    ----------
    name : str
        Short name used on the command line.
    min_points : int
        Fewest valid returns a scan needs to be matched.
    """

    name = "matcher"
    min_points = 10
    _cache_size = 4

    def prepare(self, scan: Scan):
        """Per-scan work that does not depend on the other scan (default: none)."""
        return scan

    def prepared(self, scan: Scan):
        """:meth:`prepare`, remembered for the last few scans (a scan matched as the current one
        is usually the next reference)."""
        cache = self.__dict__.setdefault("_prepared_cache", collections.OrderedDict())
        key = id(scan)
        hit = cache.get(key)
        if hit is not None and hit[0] is scan:
            cache.move_to_end(key)
            return hit[1]
        value = self.prepare(scan)
        cache[key] = (scan, value)
        while len(cache) > self._cache_size:
            cache.popitem(last=False)
        return value

    def clear_cache(self) -> None:
        """Forget the prepared scans (for timing a match from scratch)."""
        self.__dict__.pop("_prepared_cache", None)

    def __getstate__(self):
        state = self.__dict__.copy()
        state.pop("_prepared_cache", None)
        return state

    def match(self, reference: Scan, current: Scan, prior=None) -> MatchResult:
        """Estimate the vehicle's motion from ``reference`` to ``current``.

        Parameters
        ----------
        reference, current : Scan
        prior : MotionPrior or array_like (3,) or None
            Predicted vehicle motion and search windows.

        Returns
        -------
        MatchResult
            Never raises for bad scans: unusable results carry their failure and reason.
        """
        for label, scan in (("reference", reference), ("current", current)):
            if not isinstance(scan, Scan):
                return MatchResult.unusable(
                    MatchFailure.NOT_A_SCAN, f"{label} is not a Scan ({type(scan).__name__})"
                )
            if scan.n_valid < self.min_points:
                return MatchResult.unusable(
                    MatchFailure.TOO_FEW_POINTS,
                    f"{label} scan has {scan.n_valid} valid returns (fewer than {self.min_points})",
                )
        try:
            prior = as_prior(prior)
        except ValueError as exc:
            return MatchResult.unusable(MatchFailure.INVALID_PRIOR, f"invalid prior: {exc}")
        mount_ref, mount_cur = reference.sensor_pose, current.sensor_pose
        if not (mount_ref.any() or mount_cur.any()):
            return self.match_points(reference, current, prior)
        sensor_prior = prior
        if prior is not None:
            sensor_prior = dataclasses.replace(
                prior, pose=compose(compose(inverse(mount_ref), prior.pose), mount_cur)
            )
        result = self.match_points(reference, current, sensor_prior)
        if not np.all(np.isfinite(result.pose)):
            return result
        vehicle = compose(compose(mount_ref, result.pose), inverse(mount_cur))
        return dataclasses.replace(result, pose=vehicle, **_axes_to_vehicle(result, mount_ref[2]))

    @abc.abstractmethod
    def match_points(
        self, reference: Scan, current: Scan, prior: MotionPrior | None
    ) -> MatchResult:
        """Match in the scanners' frames: ``pose`` is ``reference_sensor_from_current_sensor``."""
