"""The Nao's arm IK: the batched closed form against damped least squares on Pinocchio.

Beside it, the out-of-reach (pointing) IK against the exact ray search it shortcuts,
and the pointing experiment's IK stage (seed 0's frames, tracking) in one
batched call against a ``solve_ik`` call per frame.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from eval.bench._core import BenchRow, best_time_s
from nao_kin import NaoModel, solve_ik
from nao_kin.bodies import get_body
from nao_kin.bodies.registry import NAO
from nao_kin.ik import pointing_angle_deg
from nao_kin.ik.analytic import solve_ik as analytic_solve_ik
from nao_kin.ik.analytic import solve_ik_tracking
from nao_kin.ik.geometry import arm_geometry

NAME = "ik"
GOAL_RATE = 100_000
GOAL_RATIO = 100.0
#: Goal of the out-of-reach (pointing) IK, targets/s (issue 15).
GOAL_POINTING_RATE = 100_000
#: A pointing answer is on the ray below this angle (deg): the limits' clamp moves the
#: hand by < 4e-11 m at >= 0.147 m from the shoulder, ~1.6e-8 deg.
ON_RAY_DEG = 1e-6
#: Radii equal to this (m): the exact ray search bisects to ~1e-12 m.
SAME_RADIUS_M = 1e-10
#: Where the farthest point is a flat maximum, postures this far apart (rad) reach radii
#: equal to ~1e-13 m: the two searches may stop anywhere on such a ridge.
RIDGE_RAD = 1e-4
#: A target counts as reached below this error (m), for both solvers.
SUCCESS_M = 1e-3

#: The damped-least-squares baseline: damping (m), iterations per start, starts, stop (m),
#: largest joint step (rad).
DLS_DAMPING, DLS_ITERATIONS, DLS_STARTS, DLS_TOL_M, DLS_MAX_STEP = 1e-2, 100, 5, 1e-6, 0.5


class DampedLeastSquares:
    """The obvious alternative: per target, iterate ``dq = J^T (J J^T + l^2 I)^-1 e``.

    Each iteration calls Pinocchio's ``forwardKinematics``,
    ``updateFramePlacement`` and ``computeFrameJacobian`` on the hand frame;
    the step is clipped to :data:`DLS_MAX_STEP` and the posture to the limits.
    Up to :data:`DLS_STARTS` starts, uniform within the limits (seeded),
    until the error is below :data:`DLS_TOL_M`; the best start wins.
    """

    def __init__(self, nao: NaoModel, seed: int = 0):
        self.nao = nao
        self.model = nao.model
        self.data = nao.model.createData()
        self.fid = self.model.getFrameId(nao.hand_frame)
        joints = [self.model.joints[self.model.getJointId(n)] for n in nao.arm_joints]
        self.idx_q = [j.idx_q for j in joints]
        self.idx_v = [j.idx_v for j in joints]
        self.rng = np.random.default_rng(seed)

    def _error(self, q_full: np.ndarray, p_torso: np.ndarray) -> np.ndarray:
        pin.forwardKinematics(self.model, self.data, q_full)
        return p_torso - pin.updateFramePlacement(self.model, self.data, self.fid).translation

    def solve(self, p_torso: np.ndarray) -> tuple[np.ndarray, float, int]:
        """Posture (n_arm,), final error (m) and iterations spent for one target (3,)."""
        lo, hi = self.nao.arm_lower, self.nao.arm_upper
        q_full = np.zeros(self.model.nq)
        best_q, best_err, spent = None, np.inf, 0
        for _ in range(DLS_STARTS):
            q = self.rng.uniform(lo, hi)
            for _ in range(DLS_ITERATIONS):
                q_full[self.idx_q] = q
                e = self._error(q_full, p_torso)
                if np.linalg.norm(e) < DLS_TOL_M:
                    break
                J = pin.computeFrameJacobian(
                    self.model, self.data, q_full, self.fid, pin.LOCAL_WORLD_ALIGNED
                )[:3, self.idx_v]
                dq = J.T @ np.linalg.solve(J @ J.T + DLS_DAMPING**2 * np.eye(3), e)
                dq *= min(1.0, DLS_MAX_STEP / max(np.abs(dq).max(), 1e-300))
                q = np.clip(q + dq, lo, hi)
                spent += 1
            q_full[self.idx_q] = q
            err = float(np.linalg.norm(self._error(q_full, p_torso)))
            if err < best_err:
                best_q, best_err = q, err
            if best_err < DLS_TOL_M:
                break
        return best_q, best_err, spent


def run(quick: bool = False) -> list[BenchRow]:
    """Time IK on hand points of random in-limit postures (all batched, a subset by DLS),
    the pointing IK beyond them and the pointing experiment's IK stage."""
    nao = get_body(NAO)
    n, n_loop, n_point = (2_000, 20, 20) if quick else (100_000, 200, 2_000)
    n_point_loop = 10 if quick else 500
    rng = np.random.default_rng(0)
    q0 = rng.uniform(nao.arm_lower, nao.arm_upper, (n, nao.n_arm))
    p = nao.hand_position(q0)
    solve_ik(nao, p[:10])  # compile / load the numba cache outside the timing
    t_ours = best_time_s(lambda: solve_ik(nao, p), repeat=3)
    ours = solve_ik(nao, p)
    ours_ok = ours.residual_m < SUCCESS_M

    dls = DampedLeastSquares(nao, seed=1)
    runs = []

    def loop():
        runs.clear()
        runs.extend(dls.solve(target) for target in p[:n_loop])

    t_loop = best_time_s(loop, repeat=1)
    dls_err = np.array([r[1] for r in runs])
    dls_ok = dls_err < SUCCESS_M

    ours_rate, base_rate = n / t_ours, n_loop / t_loop
    success_ours = float(ours_ok.mean())
    success_ours_subset = float(ours_ok[:n_loop].mean())
    success_dls = float(dls_ok.mean())
    reach_row = BenchRow(
        name="arm IK (reachable)",
        unit="targets",
        ours="closed form on the swivel circle, batched (numba, 1 core)",
        ours_per_s=ours_rate,
        baseline=f"Pinocchio damped least squares, <= {DLS_STARTS} random starts",
        baseline_per_s=base_rate,
        goal=f">= {GOAL_RATE:.0e}/s, >= {GOAL_RATIO:.0f}x, success >= DLS",
        goal_met=bool(ours_rate >= GOAL_RATE and ours_rate / base_rate >= GOAL_RATIO
                      and success_ours_subset >= success_dls),
        extra={
            "n_batched": n,
            "n_dls": n_loop,
            "success_threshold_m": SUCCESS_M,
            "success_ours": success_ours,
            "success_ours_on_dls_subset": success_ours_subset,
            "success_dls": success_dls,
            "max_error_ours_m": float(ours.residual_m.max()),
            "median_error_dls_m": float(np.median(dls_err)),
            "dls_iterations_per_target": float(np.mean([r[2] for r in runs])),
        },
    )
    # out of reach: rays through reachable points, 1.5 times as far
    p_far = nao.shoulder_position + 1.5 * (p[:n_point] - nao.shoulder_position)
    return [reach_row, _pointing_row(nao, p_far, n_point_loop), _experiment_row(nao, quick)]


def _pointing_row(nao, p_far: np.ndarray, n_loop: int) -> BenchRow:
    """The out-of-reach IK (closed form, then the elbow's search) against the exact ray search.

    Both batched, on the same targets; ``n_loop`` targets also one
    ``solve_ik`` call each. Judged: every answer on the ray, never nearer
    the shoulder than the exact search's (to :data:`SAME_RADIUS_M`), and where
    both reach the same radius, no farther from the preferred posture (to
    :data:`RIDGE_RAD`).
    """
    geometry = arm_geometry(nao)
    solve_ik(nao, p_far[:2])
    analytic_solve_ik(nao, p_far[:2], exact_ray=True)
    t_batch = best_time_s(lambda: solve_ik(nao, p_far), repeat=5)
    t_exact = best_time_s(lambda: analytic_solve_ik(nao, p_far, exact_ray=True), repeat=1)
    t_loop = best_time_s(lambda: [solve_ik(nao, x) for x in p_far[:n_loop]], repeat=1)
    res, ref = solve_ik(nao, p_far), analytic_solve_ik(nao, p_far, exact_ray=True)
    on = res.status == "pointing"
    angle = pointing_angle_deg(nao, res.q[on], p_far[on])
    s = nao.shoulder_position
    radius = np.linalg.norm(res.p_hand_torso - s, axis=1)
    radius_exact = np.linalg.norm(ref.p_hand_torso - s, axis=1)
    both = on & (ref.status == "pointing")
    dr = radius - radius_exact
    same = both & (np.abs(dr) <= SAME_RADIUS_M)
    q_pref = nao.rest_posture_rad
    to_pref = np.linalg.norm(res.q - q_pref, axis=1) - np.linalg.norm(ref.q - q_pref, axis=1)
    outer = int((np.abs(radius - geometry.radius_range_m[1]) < 1e-12).sum())
    rate = len(p_far) / t_batch
    never_nearer = bool((dr[both] >= -SAME_RADIUS_M).all())
    no_farther_from_pref = bool((to_pref[same] <= RIDGE_RAD).all())
    status_ok = bool(np.all(on | (res.status == ref.status)))
    return BenchRow(
        name="pointing IK (out of reach)",
        unit="targets",
        ours="the outer sphere in closed form, else a two-variable SQP over the elbow "
             "(numba, batched)",
        ours_per_s=rate,
        baseline="the exact ray search alone (48 radii, 32 bisections), batched",
        baseline_per_s=len(p_far) / t_exact,
        goal=f">= {GOAL_POINTING_RATE:.0e}/s, on the ray, never nearer than the exact search",
        goal_met=bool(rate >= GOAL_POINTING_RATE and (angle < ON_RAY_DEG).all() and never_nearer
                      and no_farther_from_pref and status_ok),
        extra={
            "n_batched": len(p_far),
            "n_pointing": int(on.sum()),
            "n_outer_sphere": outer,
            "on_ray_threshold_deg": ON_RAY_DEG,
            "n_off_ray": int((angle >= ON_RAY_DEG).sum()),
            "max_angle_deg": float(angle.max()) if angle.size else 0.0,
            "n_pointing_where_exact_finds_none": int((on & (ref.status != "pointing")).sum()),
            "n_same_radius_as_exact": int(same.sum()),
            "n_farther_than_exact": int((both & (dr > SAME_RADIUS_M)).sum()),
            "n_nearer_than_exact": int((both & (dr < -SAME_RADIUS_M)).sum()),
            "max_farther_m": float(dr[both].max()) if both.any() else 0.0,
            "n_same_posture_as_exact": int((same & (np.abs(res.q - ref.q).max(axis=1)
                                                    < RIDGE_RAD)).sum()),
            "per_call_loop_per_s": n_loop / t_loop,
        },
    )


def _experiment_row(nao, quick: bool) -> BenchRow:
    """The pointing experiment's IK stage on seed 0's frames: one tracking call, or per frame."""
    from babbling import Observer
    from eval.experiments.pointing import (
        CAMERA_RATE_HZ,
        log_frames,
        person_for,
        pointing_observation,
    )
    from eval.experiments.robots import rest_posture

    cfg = person_for(nao)
    if quick:
        cfg = cfg.replace(n_detected=40)
    observer = Observer(pointing_observation(nao), frame_rate_hz=CAMERA_RATE_HZ, body=nao)
    log = log_frames(nao, cfg, observer, 0)
    seen, frame = log.p_obs_m[log.detected], nao.marker_frame

    def per_frame():
        prev, out = rest_posture(nao), np.empty((len(seen), 4))
        for i, x in enumerate(seen):
            out[i] = prev = solve_ik(nao, x, q_preferred=prev, frame=frame).q
        return out

    solve_ik_tracking(nao, seen[:2], rest_posture(nao), frame)  # the marker's geometry, cached
    t_batch = best_time_s(lambda: solve_ik_tracking(nao, seen, rest_posture(nao), frame),
                          repeat=1)
    t_loop = best_time_s(per_frame, repeat=1)
    same = bool(np.array_equal(per_frame(),
                               solve_ik_tracking(nao, seen, rest_posture(nao), frame).q))
    return BenchRow(
        name="pointing experiment IK stage (seed 0)",
        unit="frames",
        ours="one tracking call (solve_ik_tracking, a compiled loop)",
        ours_per_s=len(seen) / t_batch,
        baseline="one solve_ik call per frame, preferring the previous answer",
        baseline_per_s=len(seen) / t_loop,
        goal="the same postures, bit for bit",
        goal_met=same,
        extra={"n_frames": len(seen), "batched_s": t_batch, "per_frame_s": t_loop,
               "identical": same},
    )
