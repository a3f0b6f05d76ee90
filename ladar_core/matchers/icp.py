"""Open3D ICP behind the matcher interface: the baseline the histogram matchers are measured by.

Scans become point clouds at z = 0. Point-to-plane ICP needs normals; Open3D's
``estimate_normals`` on a flat cloud returns normals along z, so the in-plane normals of the
scan's local line fits (:mod:`.features`) are used instead, and only points that lie on a line are
kept. ICP needs an initial guess: the prior's pose (zero motion without one); it has no search
window of its own beyond its correspondence distance.

After ICP converges, its correspondences give the match's information matrix as for the histogram
matcher's refinement (:mod:`.constraints`): the covariance, and the axes that the scans do not
constrain (a hallway), flagged degenerate. The pose is ICP's own (the baseline is left as Open3D
computes it; holding a flagged axis at the guess made ICP's drift on the scene family worse).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..checks import check_choice_field, check_integer_fields, check_real_fields
from ..prep.features import DEFAULT_HALF_WINDOW, local_geometry
from ..scan import Scan
from ..sim.open3d_support import import_open3d
from .base import Matcher, MatchFailure, MatchResult, MotionPrior, configured
from .constraints import (
    MIN_CONSTRAINT_SHARE,
    MIN_DIRECTION_SUPPORT,
    ConstraintSummary,
    point_to_line_information,
    summarize_constraints,
)
from .diagnostics import IcpDiagnostics

__all__ = ["IcpConfig", "IcpMatcher"]


@dataclasses.dataclass(frozen=True)
class IcpConfig:
    """Settings of the ICP baseline.

    Attributes
    ----------
    method : {"point_to_plane", "point_to_point"}
    max_correspondence_distance : float
        Metres.
    max_iterations : int
    relative_fitness, relative_rmse : float
        Open3D's convergence thresholds.
    min_fitness : float
        Least share of the current scan's points with a correspondence for a usable match.
    min_constraint_share, min_direction_support, motion_sigma_share
        Weak directions and covariance, as :class:`.histogram.HistogramConfig`'s.
    correlated_points : float
        Residuals that share one local line fit (the covariance is scaled up by it): by default
        the points of one fit of :func:`.features.local_geometry`, which ICP's scans use.
    """

    method: str = "point_to_plane"
    max_correspondence_distance: float = 0.5
    max_iterations: int = 30
    relative_fitness: float = 1e-6
    relative_rmse: float = 1e-6
    min_fitness: float = 0.3
    min_constraint_share: float = MIN_CONSTRAINT_SHARE
    min_direction_support: float = MIN_DIRECTION_SUPPORT
    correlated_points: float = 2.0 * DEFAULT_HALF_WINDOW + 1.0
    motion_sigma_share: float = 0.05

    def __post_init__(self):
        check_choice_field(self, "method", ("point_to_plane", "point_to_point"))
        check_real_fields(self, ("max_correspondence_distance",), low=0.0, low_open=True)
        check_integer_fields(self, ("max_iterations",), low=1)
        check_real_fields(self, ("relative_fitness", "relative_rmse"), low=0.0)
        check_real_fields(self, ("min_fitness", "min_constraint_share"), low=0.0, high=1.0)
        check_real_fields(self, ("min_direction_support", "motion_sigma_share"), low=0.0)
        check_real_fields(self, ("correlated_points",), low=1.0)


class IcpMatcher(Matcher):
    """Open3D ICP (point-to-plane with in-plane normals, or point-to-point).

    Parameters
    ----------
    config : IcpConfig, optional
    **settings
        Overrides of :class:`IcpConfig` fields, e.g. ``method="point_to_point"``.
    """

    def __init__(self, config: IcpConfig | None = None, **settings):
        method = settings.get("method", (config or IcpConfig()).method)
        self.name = "icp" if method == "point_to_plane" else "icp-point"
        self.config = configured(IcpConfig, config, settings, self.name)
        self._o3d = import_open3d()
        registration = self._o3d.pipelines.registration
        self._estimation = (
            registration.TransformationEstimationPointToPlane()
            if self.config.method == "point_to_plane"
            else registration.TransformationEstimationPointToPoint()
        )
        self._criteria = registration.ICPConvergenceCriteria(
            relative_fitness=self.config.relative_fitness,
            relative_rmse=self.config.relative_rmse,
            max_iteration=self.config.max_iterations,
        )

    def __getstate__(self):
        state = super().__getstate__()
        for key in ("_o3d", "_estimation", "_criteria"):
            state.pop(key, None)
        return state

    def __setstate__(self, state):
        self.__init__(state["config"])

    def __repr__(self) -> str:
        return f"IcpMatcher({self.config})"

    def prepare(self, scan: Scan):
        """The scan's line points as an Open3D point cloud with in-plane normals."""
        o3d = self._o3d
        geometry = local_geometry(scan)
        keep = geometry.weight > 0
        n = int(keep.sum())
        cloud = o3d.geometry.PointCloud(
            o3d.utility.Vector3dVector(np.column_stack([geometry.points[keep], np.zeros(n)]))
        )
        cloud.normals = o3d.utility.Vector3dVector(
            np.column_stack([geometry.normal[keep], np.zeros(n)])
        )
        return cloud

    def match_points(self, reference: Scan, current: Scan, prior: MotionPrior | None):
        target = self.prepared(reference)
        source = self.prepared(current)
        if len(target.points) < self.min_points or len(source.points) < self.min_points:
            return MatchResult.unusable(
                MatchFailure.TOO_FEW_LINE_POINTS, "too few points on lines for ICP"
            )
        guess = np.zeros(3) if prior is None else prior.pose
        init = np.eye(4)
        c, s = math.cos(guess[2]), math.sin(guess[2])
        init[:2, :2] = [[c, -s], [s, c]]
        init[:2, 3] = guess[:2]
        result = self._o3d.pipelines.registration.registration_icp(
            source,
            target,
            self.config.max_correspondence_distance,
            init,
            self._estimation,
            self._criteria,
        )
        transform = np.asarray(result.transformation)
        pose = np.array(
            [transform[0, 3], transform[1, 3], math.atan2(transform[1, 0], transform[0, 0])]
        )
        diagnostics = IcpDiagnostics(fitness=result.fitness, inlier_rmse=result.inlier_rmse)
        if result.fitness < self.config.min_fitness:
            return MatchResult.unusable(
                MatchFailure.LOW_FITNESS,
                f"ICP fitness {result.fitness:.2f} below {self.config.min_fitness:.2f}",
                diagnostics,
            )
        summary = self._constraints(source, target, result, pose)
        if summary is None:
            return MatchResult.unusable(
                MatchFailure.LOW_FITNESS, "ICP kept no correspondence", diagnostics
            )
        return MatchResult(
            pose=pose,
            usable=True,
            quality=float(result.fitness),
            degenerate_x=summary.degenerate[0],
            degenerate_y=summary.degenerate[1],
            covariance=summary.covariance,
            diagnostics=diagnostics,
        )

    def _constraints(self, source, target, result, pose: np.ndarray) -> ConstraintSummary | None:
        """What ICP's final correspondences fix of the pose (None without any)."""
        pairs = np.asarray(result.correspondence_set)
        if pairs.shape[0] == 0:
            return None
        cfg = self.config
        c, s = math.cos(pose[2]), math.sin(pose[2])
        rotated = np.asarray(source.points)[pairs[:, 0], :2] @ np.array([[c, s], [-s, c]])
        normal = np.asarray(target.normals)[pairs[:, 1], :2]
        residual = np.einsum(
            "ij,ij->i", normal, rotated + pose[:2] - np.asarray(target.points)[pairs[:, 1], :2]
        )
        weight = np.ones(pairs.shape[0])
        return summarize_constraints(
            point_to_line_information(rotated, normal, weight),
            float(pairs.shape[0]),
            normal,
            weight,
            sigma2=float(np.mean(residual**2)),
            min_constraint_share=cfg.min_constraint_share,
            min_direction_support=cfg.min_direction_support,
            correlated_points=cfg.correlated_points,
            pose=pose,
            motion_share=cfg.motion_sigma_share,
        )
