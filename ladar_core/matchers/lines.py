"""The line-based matcher: the motion from the lines of two scans (thesis section 4.2.3).

The thesis: "Extraction of rotation and translation is possible using this method by using a
search window for each line found between two consecutive scans. By using the angle to each
line, and the distance to the point normal to the line, rotation and movement could be
extracted". Here, step by step:

1. **Lines** of each scan (:func:`ladar_core.prep.lines.extract_lines`), in the Hough form
   ``(rho, theta)`` with their covariances.
2. **Candidate pairs**: the current scan's lines are moved into the reference frame by the prior
   (zero motion without one); a reference line and a current line are a candidate pair when
   their ``theta`` differ by at most the rotation window, their ``rho`` by at most what the
   translation window allows, and their extents along the line overlap (within the translation
   window and a margin).
3. **Rotation** from the paired ``theta``: the candidate difference with the most support
   (summed inverse variances of the candidates within ``angle_tolerance_deg`` of it), then the
   inverse-variance weighted mean of those.
4. **Translation** from the paired ``rho``: each rotation-consistent pair says ``n . t = d rho``
   (``n`` the line's normal). Translations that satisfy one or two such equations are tried as
   hypotheses and the one that explains the most points' lines is kept; each current line is then
   paired with the reference line nearest to it in ``rho``, and the pose is refined by weighted
   least squares (Gauss–Newton on ``(x, y, psi)``, the residuals of ``rho`` and ``theta``
   weighted by the inverse of their covariances), re-pairing until the pairs stay the same.
5. **Covariance and degeneracy**: the inverse of the normal matrix is the covariance (scaled up
   by the reduced chi-square when the residuals exceed the modelled noise). A translation
   direction whose information, once the rotation is accounted for, is a negligible share of
   the strongest direction's is not constrained by the paired lines (a hallway: every wall runs
   along it): it is flagged, held at the prior and infinite in the covariance.

Too few lines in either scan, no candidate pairs, or fewer than ``min_pairs`` lines paired make
an unusable match with its reason.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..checks import check_integer_fields, check_real_fields, expected
from ..prep.lines import LineConfig, LineSet, extract_lines
from ..scan import Scan
from .base import Matcher, MatchFailure, MatchResult, MotionPrior
from .diagnostics import LineDiagnostics

__all__ = ["LineMatcher", "LineMatcherConfig"]

TWO_PI = 2.0 * math.pi


def _wrap(angle):
    return np.mod(angle + math.pi, TWO_PI) - math.pi


@dataclasses.dataclass(frozen=True)
class LineMatcherConfig:
    """Settings of the line-based matcher.

    Attributes
    ----------
    lines : LineConfig
        Line extraction settings.
    max_rotation_deg : float
        Rotation search half-width about the prior's turn (zero without a prior), degrees.
    max_translation : float
        Translation search half-width per axis about the prior's, metres.
    angle_tolerance_deg : float
        Paired lines agree with the rotation within this, degrees (beyond their own uncertainty).
    rho_tolerance : float
        Paired lines agree in ``rho`` within this plus three of their combined 1-sigma, metres.
    overlap_margin : float
        Paired lines' extents along the line may miss each other by this (plus the translation
        window), metres.
    min_lines : int
        Fewest lines each scan needs.
    min_pairs : int
        Fewest current lines that must be paired for a usable match.
    min_constraint_ratio : float
        A translation direction whose information is below this share of the strongest one's is
        degenerate (1e-3: its 1-sigma is over about 30 times the other's).
    iterations : int
        Most rounds of re-pairing and least squares.
    max_hypotheses : int
        The pairs, strongest first, whose pairwise intersections are tried as translations.
    """

    lines: LineConfig = dataclasses.field(default_factory=LineConfig)
    max_rotation_deg: float = 30.0
    max_translation: float = 1.0
    angle_tolerance_deg: float = 2.0
    rho_tolerance: float = 0.05
    overlap_margin: float = 0.2
    min_lines: int = 2
    min_pairs: int = 2
    min_constraint_ratio: float = 1e-3
    iterations: int = 6
    max_hypotheses: int = 12

    def __post_init__(self):
        if not isinstance(self.lines, LineConfig):
            raise expected("LineMatcherConfig.lines", "a LineConfig", self.lines)
        positive = (
            "max_rotation_deg",
            "max_translation",
            "angle_tolerance_deg",
            "rho_tolerance",
            "min_constraint_ratio",
        )
        check_real_fields(self, positive, low=0.0, low_open=True)
        check_real_fields(self, ("overlap_margin",), low=0.0)
        check_integer_fields(
            self, ("min_lines", "min_pairs", "iterations", "max_hypotheses"), low=1
        )


_LINE_FIELDS = {f.name for f in dataclasses.fields(LineConfig)}
_MATCHER_FIELDS = {f.name for f in dataclasses.fields(LineMatcherConfig)}


class LineMatcher(Matcher):
    """Motion from paired lines in Hough form (thesis section 4.2.3).

    Parameters
    ----------
    config : LineMatcherConfig, optional
    **settings
        Overrides of :class:`LineMatcherConfig` fields, or of the extraction's
        :class:`~ladar_core.prep.lines.LineConfig` fields (e.g. ``range_sigma=0.01``).

    Raises
    ------
    ValueError
        On a setting neither config has, or an invalid value.
    """

    name = "lines"

    def __init__(self, config: LineMatcherConfig | None = None, **settings):
        unknown = set(settings) - _LINE_FIELDS - _MATCHER_FIELDS
        if unknown:
            raise ValueError(
                f"the lines matcher has no setting {', '.join(sorted(unknown))}; settings: "
                f"{', '.join(sorted((_MATCHER_FIELDS - {'lines'}) | _LINE_FIELDS))}"
            )
        config = config or LineMatcherConfig()
        line_settings = {k: v for k, v in settings.items() if k in _LINE_FIELDS}
        own = {k: v for k, v in settings.items() if k in _MATCHER_FIELDS}
        if line_settings:
            own["lines"] = dataclasses.replace(own.get("lines", config.lines), **line_settings)
        self.config = dataclasses.replace(config, **own)

    def __repr__(self) -> str:
        return f"LineMatcher({self.config})"

    def prepare(self, scan: Scan) -> LineSet:
        """The scan's lines."""
        return extract_lines(scan, self.config.lines)

    def match_points(self, reference: Scan, current: Scan, prior: MotionPrior | None):
        cfg = self.config
        ref, cur = self.prepared(reference), self.prepared(current)
        for label, lines in (("reference", ref), ("current", cur)):
            if len(lines) < cfg.min_lines:
                return MatchResult.unusable(
                    MatchFailure.TOO_FEW_LINES,
                    f"{label} scan has {len(lines)} lines (fewer than {cfg.min_lines})",
                )
        prior_pose = np.zeros(3) if prior is None else prior.pose
        rotation_window = math.radians(cfg.max_rotation_deg)
        translation_window = cfg.max_translation
        if prior is not None:
            rotation_window = min(rotation_window, prior.rotation_window)
            translation_window = min(translation_window, prior.translation_window)
        diagnostics = LineDiagnostics(reference_lines=ref, current_lines=cur)
        pairs = _candidates(cfg, ref, cur, prior_pose, rotation_window, translation_window)
        if pairs["i"].size == 0:
            return MatchResult.unusable(
                MatchFailure.OUTSIDE_SEARCH_WINDOW,
                "no line pairs within the search window",
                diagnostics,
            )
        psi, consistent = _rotation(cfg, pairs, prior_pose[2])
        pairs = {key: value[consistent] for key, value in pairs.items()}
        if np.unique(pairs["j"]).size < cfg.min_pairs:
            return MatchResult.unusable(
                MatchFailure.TOO_FEW_LINE_PAIRS,
                f"{np.unique(pairs['j']).size} current lines agree on a rotation "
                f"(fewer than {cfg.min_pairs})",
                diagnostics,
            )
        translation = _best_translation(
            cfg, ref, cur, pairs, psi, prior_pose[:2], translation_window
        )
        pose = np.array([translation[0], translation[1], psi])
        try:
            solved = _refine(cfg, ref, cur, pairs, pose, prior_pose)
        except np.linalg.LinAlgError as exc:  # paired lines that fix nothing at all
            return MatchResult.unusable(
                MatchFailure.SINGULAR,
                f"the paired lines give singular normal equations ({exc})",
                diagnostics,
            )
        diagnostics = dataclasses.replace(diagnostics, **solved["diagnostics"])
        if solved["failure"]:
            return MatchResult.unusable(
                MatchFailure.TOO_FEW_LINE_PAIRS, solved["failure"], diagnostics
            )
        paired = np.unique(solved["j"])
        quality = float(cur.n_points[paired].sum() / max(cur.n_points.sum(), 1))
        return MatchResult(
            pose=solved["pose"],
            usable=True,
            quality=quality,
            degenerate_x=bool(solved["degenerate"][0]),
            degenerate_y=bool(solved["degenerate"][1]),
            covariance=solved["covariance"],
            diagnostics=diagnostics,
        )


def _moved(cur: LineSet, pose) -> tuple[np.ndarray, np.ndarray]:
    """The current lines in the reference frame under ``pose``: ``rho`` (may be negative) and
    ``theta``."""
    theta = cur.theta + pose[2]
    return cur.rho + pose[0] * np.cos(theta) + pose[1] * np.sin(theta), theta


def _candidates(cfg, ref: LineSet, cur: LineSet, pose, rotation_window, translation_window):
    """Candidate pairs (reference i, current j) within the search windows, as flat arrays: ``i``,
    ``j``, ``sign`` (-1 where the current line is seen with its normal reversed), ``d_theta``
    (remaining rotation), ``weight`` (inverse variance of ``d_theta``)."""
    rho_c, theta_c = _moved(cur, pose)
    d_theta = _wrap(ref.theta[:, None] - theta_c[None, :])
    sign = np.where(np.abs(d_theta) > 0.5 * math.pi, -1.0, 1.0)
    d_theta = np.where(sign < 0, _wrap(d_theta + math.pi), d_theta)
    d_rho = ref.rho[:, None] - sign * rho_c[None, :]
    var_rho = ref.covariance[:, None, 0, 0] + cur.covariance[None, :, 0, 0]
    var_theta = ref.covariance[:, None, 1, 1] + cur.covariance[None, :, 1, 1]
    reach = translation_window * (np.abs(np.cos(ref.theta)) + np.abs(np.sin(ref.theta)))
    ok = np.abs(d_theta) <= rotation_window + math.radians(cfg.angle_tolerance_deg)
    ok &= np.abs(d_rho) <= reach[:, None] + cfg.rho_tolerance + 3.0 * np.sqrt(var_rho)
    # Extents along each reference line, the current end points moved by the prior.
    c, s = math.cos(pose[2]), math.sin(pose[2])
    along = np.column_stack([-np.sin(ref.theta), np.cos(ref.theta)])  # (k_r, 2)
    ends_r = np.stack([np.einsum("ij,ij->i", e, along) for e in (ref.start, ref.end)])
    to_reference = np.array([[c, s], [-s, c]])  # points as rows: p @ R(psi).T
    ends_c = np.stack([along @ (e @ to_reference + pose[:2]).T for e in (cur.start, cur.end)])
    slack = math.sqrt(2.0) * translation_window + cfg.overlap_margin
    gap = np.maximum(
        ends_c.min(axis=0) - ends_r.max(axis=0)[:, None],
        ends_r.min(axis=0)[:, None] - ends_c.max(axis=0),
    )
    ok &= gap <= slack
    i, j = np.nonzero(ok)
    return {
        "i": i,
        "j": j,
        "sign": sign[i, j],
        "d_theta": d_theta[i, j],
        "weight": 1.0 / var_theta[i, j],
    }


def _rotation(cfg, pairs, prior_psi: float):
    """The rotation with the most support among the candidates' ``d_theta``; the mask of the
    candidates that agree with it."""
    d_theta, weight = pairs["d_theta"], pairs["weight"]
    tolerance = math.radians(cfg.angle_tolerance_deg)
    near = np.abs(d_theta[:, None] - d_theta[None, :]) <= tolerance
    support = near.astype(float) @ weight
    best = int(np.argmax(support))
    agree = near[best]
    residual = float(np.average(d_theta[agree], weights=weight[agree]))
    consistent = np.abs(d_theta - residual) <= tolerance
    return float(_wrap(prior_psi + residual)), consistent


def _equations(ref: LineSet, cur: LineSet, pairs, psi: float):
    """Each pair's translation equation ``n . t = b`` under the rotation ``psi``: normals (P, 2),
    right-hand sides (P,) and their 1-sigma (P,)."""
    theta = cur.theta[pairs["j"]] + psi
    normal = np.column_stack([np.cos(theta), np.sin(theta)])
    b = pairs["sign"] * ref.rho[pairs["i"]] - cur.rho[pairs["j"]]
    sigma = np.sqrt(ref.covariance[pairs["i"], 0, 0] + cur.covariance[pairs["j"], 0, 0])
    return normal, b, sigma


def _best_translation(cfg, ref, cur, pairs, psi, prior_xy, window) -> np.ndarray:
    """The translation hypothesis (from one or two pairs' equations, or the prior) that puts the
    most current line points on a paired reference line."""
    normal, b, sigma = _equations(ref, cur, pairs, psi)
    tolerance = cfg.rho_tolerance + 3.0 * sigma
    strength = cur.n_points[pairs["j"]].astype(float)
    top = np.argsort(-strength / sigma, kind="stable")[: cfg.max_hypotheses]
    # One equation: the prior moved along the normal onto it. Two: their intersection.
    single = prior_xy + normal[top] * (b[top] - normal[top] @ prior_xy)[:, None]
    p, q = np.triu_indices(top.size, k=1)
    n_p, n_q = normal[top[p]], normal[top[q]]
    det = n_p[:, 0] * n_q[:, 1] - n_p[:, 1] * n_q[:, 0]
    crossing = np.abs(det) > math.sin(math.radians(20.0))
    det, b_p, b_q = det[crossing], b[top[p]][crossing], b[top[q]][crossing]
    n_p, n_q = n_p[crossing], n_q[crossing]
    double = np.column_stack(
        [(b_p * n_q[:, 1] - b_q * n_p[:, 1]) / det, (n_p[:, 0] * b_q - n_q[:, 0] * b_p) / det]
    )
    hypotheses = np.vstack([prior_xy[None, :], single, double])
    hypotheses = hypotheses[np.all(np.abs(hypotheses - prior_xy) <= window + 1e-9, axis=1)]
    if hypotheses.shape[0] == 0:
        return prior_xy.copy()
    explained = np.abs(hypotheses @ normal.T - b) <= tolerance  # (H, P)
    order = np.argsort(pairs["j"], kind="stable")
    heads = np.flatnonzero(np.diff(pairs["j"][order], prepend=-1))
    per_line = np.logical_or.reduceat(explained[:, order], heads, axis=1)  # (H, lines)
    score = per_line @ cur.n_points[pairs["j"][order][heads]].astype(float)
    distance = np.hypot(*(hypotheses - prior_xy).T)
    best = np.lexsort((distance, -score))[0]
    return hypotheses[best]


def _nearest_pairs(cfg, ref, cur, pairs, pose, prior_psi: float):
    """For each current line, the candidate reference line nearest in ``rho`` under ``pose``
    (within the tolerances); indices into the candidate arrays."""
    normal, b, sigma = _equations(ref, cur, pairs, pose[2])
    miss = np.abs(normal @ pose[:2] - b)
    d_theta = np.abs(_wrap(pairs["d_theta"] - (pose[2] - prior_psi)))
    ok = (miss <= cfg.rho_tolerance + 3.0 * sigma) & (
        d_theta <= math.radians(cfg.angle_tolerance_deg)
    )
    index = np.flatnonzero(ok)
    order = index[np.lexsort((miss[index] / sigma[index], pairs["j"][index]))]
    first = np.diff(pairs["j"][order], prepend=-1) != 0
    return order[first]


def _refine(cfg, ref: LineSet, cur: LineSet, pairs, pose, prior_pose):
    """Pairing and weighted least squares in turn; the pose, covariance and degeneracy (and
    fields of :class:`LineDiagnostics`)."""
    out = {"failure": "", "diagnostics": {}}
    chosen = None
    history = []
    for _ in range(cfg.iterations):
        picked = _nearest_pairs(cfg, ref, cur, pairs, pose, prior_pose[2])
        if picked.size < cfg.min_pairs:
            out["failure"] = f"{picked.size} line pairs after pairing (fewer than {cfg.min_pairs})"
            out["diagnostics"] = {"pose_history": np.array(history)}
            return out
        same = chosen is not None and np.array_equal(picked, chosen)
        chosen = picked
        for _ in range(2):
            hessian, gradient, chi2 = _normal_equations(ref, cur, pairs, chosen, pose)
            damping = 1e-9 * np.trace(hessian) * np.diag([1.0, 1.0, 0.0])
            pose = pose - np.linalg.solve(hessian + damping, gradient)
            pose[2] = float(_wrap(pose[2]))
        history.append(pose.copy())
        if same:
            break
    hessian, _, chi2 = _normal_equations(ref, cur, pairs, chosen, pose)
    schur = hessian[:2, :2] - np.outer(hessian[:2, 2], hessian[2, :2]) / hessian[2, 2]
    eigenvalues, eigenvectors = np.linalg.eigh(schur)
    weak = eigenvalues < cfg.min_constraint_ratio * eigenvalues[-1]
    unconstrained = eigenvectors[:, weak]  # (2, number of weak directions)
    # An axis is flagged when a weak direction leans on it; the weak directions are held at the
    # prior, not left where the noise put them.
    degenerate = np.any(np.abs(unconstrained) >= 0.5, axis=1)
    pose[:2] += unconstrained @ (unconstrained.T @ (prior_pose[:2] - pose[:2]))
    dof = 2 * chosen.size - 3
    scale = max(1.0, chi2 / dof) if dof > 0 else 1.0
    covariance = scale * (np.linalg.pinv(hessian) if weak.any() else np.linalg.inv(hessian))
    covariance[:2][degenerate] = np.inf
    covariance[:, :2][:, degenerate] = np.inf
    out.update(
        pose=pose,
        covariance=covariance,
        degenerate=degenerate,
        j=pairs["j"][chosen],
        diagnostics={
            "pairs": np.column_stack([pairs["i"][chosen], pairs["j"][chosen]]),
            "pose_history": np.array(history),
            "chi2": chi2,
            "information_eigenvalues": eigenvalues,
        },
    )
    return out


def _normal_equations(ref: LineSet, cur: LineSet, pairs, chosen, pose):
    """Gauss–Newton normal matrix (3, 3), gradient (3,) and chi-square of the chosen pairs'
    ``rho`` and ``theta`` residuals at ``pose``.

    A pair's residuals are ``r_rho = sign rho_r - (rho_c + n . t)`` and
    ``r_theta = theta_r (+ pi if sign < 0) - theta_c - psi`` with ``n`` the moved current line's
    normal; their covariance adds the reference line's and the current line's, the latter through
    ``d r / d (rho_c, theta_c) = [[-1, -lever], [0, -1]]``, ``lever = d (n . t) / d psi``.
    """
    i, j, sign = pairs["i"][chosen], pairs["j"][chosen], pairs["sign"][chosen]
    theta = cur.theta[j] + pose[2]
    c, s = np.cos(theta), np.sin(theta)
    lever = c * pose[1] - s * pose[0]
    r_rho = sign * ref.rho[i] - (cur.rho[j] + c * pose[0] + s * pose[1])
    r_theta = _wrap(ref.theta[i] + np.where(sign < 0, math.pi, 0.0) - theta)
    cr, cc = ref.covariance[i], cur.covariance[j]
    p, q, r = cc[:, 0, 0], cc[:, 0, 1], cc[:, 1, 1]
    a = cr[:, 0, 0] + p + 2.0 * lever * q + lever**2 * r
    b = sign * cr[:, 0, 1] + q + lever * r
    d = cr[:, 1, 1] + r
    det = a * d - b * b
    w_rr, w_rt, w_tt = d / det, -b / det, a / det  # the inverse of [[a, b], [b, d]]
    # Jacobian rows: d r_rho / d (x, y, psi) = (-c, -s, -lever); d r_theta = (0, 0, -1).
    u = w_rr * r_rho + w_rt * r_theta
    v = w_rt * r_rho + w_tt * r_theta
    k = w_rr * lever + w_rt  # weight of the psi column mixing both rows
    hessian = np.empty((3, 3))
    hessian[0, 0] = w_rr @ (c * c)
    hessian[0, 1] = hessian[1, 0] = w_rr @ (c * s)
    hessian[1, 1] = w_rr @ (s * s)
    hessian[0, 2] = hessian[2, 0] = k @ c
    hessian[1, 2] = hessian[2, 1] = k @ s
    hessian[2, 2] = float(np.sum(w_rr * lever**2 + 2.0 * w_rt * lever + w_tt))
    gradient = -np.array([u @ c, u @ s, u @ lever + v.sum()])
    chi2 = float(r_rho @ u + r_theta @ v)
    return hessian, gradient, chi2
