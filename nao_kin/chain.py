"""Serial chains read off a Pinocchio model, evaluated in batches.

:class:`SerialChain` takes the joint placements, axes and the end frame's
placement from the Pinocchio model, so the model stays the single source of
truth for every dimension; the batched evaluation is the closed-form product
of those transforms, compiled with numba (:mod:`nao_kin._kernels`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

import nao_kin._kernels as _kernels
from nao_kin._checks import rows
from nao_kin._split import default_threads, run_split
from nao_kin.errors import URDFError

_AXIS_OF = {
    "JointModelRX": (1.0, 0.0, 0.0),
    "JointModelRY": (0.0, 1.0, 0.0),
    "JointModelRZ": (0.0, 0.0, 1.0),
}


def _joint_axis(joint: pin.JointModel, name: str) -> np.ndarray:
    short = joint.shortname()
    if short in _AXIS_OF:
        return np.array(_AXIS_OF[short])
    if short == "JointModelRevoluteUnaligned":
        axis = np.array(joint.extract().axis, dtype=float)
        return axis / np.linalg.norm(axis)
    raise URDFError(f"joint {name!r} is of type {short}; only revolute joints are supported")


@dataclass(frozen=True)
class SerialChain:
    """The kinematic chain from the model's root frame to one frame.

    ``T_root_end(q) = F_1 Rot(a_1, q_1) ... F_n Rot(a_n, q_n) E``, where the
    ``n`` active joints are the ones named; other joints on the path are held
    at zero and folded into the fixed transforms.

    Attributes
    ----------
    joint_names : tuple of str
        The active joints, root to tip.
    end_frame : str
        The frame whose pose the chain gives.
    fixed_R : ndarray, shape (n, 3, 3)
    fixed_t : ndarray, shape (n, 3)
        Placement of each active joint in the previous active joint's frame (m).
    axes : ndarray, shape (n, 3)
        Unit rotation axis of each active joint, in its own frame.
    end_R : ndarray, shape (3, 3)
    end_t : ndarray, shape (3,)
        The end frame in the last active joint's frame (m).
    kinds : ndarray of int64, shape (n,)
        Derived on construction (any value passed is recomputed): which
        joints the position kernel may treat as plain x/y/z rotations.
    """

    joint_names: tuple[str, ...]
    end_frame: str
    fixed_R: np.ndarray
    fixed_t: np.ndarray
    axes: np.ndarray
    end_R: np.ndarray
    end_t: np.ndarray
    kinds: np.ndarray | None = None

    def __post_init__(self) -> None:
        # per joint, the kernel's fast case: about x, y or z with an unrotated placement
        kinds = np.full(len(self.joint_names), _kernels.KIND_GENERAL, dtype=np.int64)
        for j in range(len(self.joint_names)):
            k = int(np.argmax(np.abs(self.axes[j])))
            aligned = abs(abs(self.axes[j, k]) - 1.0) < 1e-15
            if aligned and np.array_equal(self.fixed_R[j], np.eye(3)):
                kinds[j] = k
        object.__setattr__(self, "kinds", kinds)

    @classmethod
    def from_model(
        cls, model: pin.Model, joint_names: tuple[str, ...], end_frame: str
    ) -> SerialChain:
        """Read the chain to ``end_frame`` with ``joint_names`` active.

        Raises
        ------
        URDFError
            If a joint or the frame is missing, or the joints are not all on
            the path from the root to the frame, in that order.
        """
        if not model.existFrame(end_frame):
            raise URDFError(f"the URDF has no frame {end_frame!r}; add it to the URDF")
        frame = model.frames[model.getFrameId(end_frame)]
        path = []  # joint ids, tip to root (excluding the universe)
        jid = frame.parentJoint
        while jid > 0:
            path.append(jid)
            jid = model.parents[jid]
        path.reverse()
        names_on_path = [model.names[j] for j in path]
        for name in joint_names:
            if not model.existJointName(name):
                raise URDFError(f"the URDF has no joint {name!r}; add it to the URDF")
            if name not in names_on_path:
                raise URDFError(f"joint {name!r} is not on the path to frame {end_frame!r}")
        active = [names_on_path.index(n) for n in joint_names]
        if active != sorted(active):
            raise URDFError(f"joints {joint_names} are not in root-to-tip order")

        fixed_R, fixed_t, axes = [], [], []
        acc = pin.SE3.Identity()  # accumulated fixed transform since the last active joint
        for pos, jid in enumerate(path):
            acc = acc * model.jointPlacements[jid]
            if pos in active:
                fixed_R.append(acc.rotation.copy())
                fixed_t.append(acc.translation.copy())
                axes.append(_joint_axis(model.joints[jid], model.names[jid]))
                acc = pin.SE3.Identity()
            # a passive joint at q = 0 adds no motion: its placement stays in ``acc``
        end = acc * frame.placement
        k = len(joint_names)
        return cls(
            joint_names=tuple(joint_names),
            end_frame=end_frame,
            fixed_R=np.ascontiguousarray(np.array(fixed_R).reshape(k, 3, 3)),
            fixed_t=np.ascontiguousarray(np.array(fixed_t).reshape(k, 3)),
            axes=np.ascontiguousarray(np.array(axes).reshape(k, 3)),
            end_R=np.ascontiguousarray(end.rotation),
            end_t=np.ascontiguousarray(end.translation),
        )

    @property
    def n_joints(self) -> int:
        """Number of active joints."""
        return len(self.joint_names)

    def positions(self, q: np.ndarray) -> np.ndarray:
        """End-frame origin in the root frame.

        Parameters
        ----------
        q : ndarray, shape (..., n_joints), rad, already validated

        Returns
        -------
        ndarray, shape (..., 3), m
        """
        flat = rows(np.asarray(q, dtype=np.float64))
        return self.positions_transposed(np.ascontiguousarray(flat.T)).reshape(
            q.shape[:-1] + (3,)
        )

    def positions_transposed(self, qT: np.ndarray, n_threads: int | None = None) -> np.ndarray:
        """:meth:`positions` for angles laid out one column per sample.

        Parameters
        ----------
        qT : ndarray, shape (n_joints, n), C-contiguous, validated
        n_threads : int, optional
            Threads to split the batch over; by default one per 65,536
            samples, at most the usable cores (:mod:`nao_kin._split`). The
            result is the same bytes for any number of threads.

        Returns
        -------
        ndarray, shape (n, 3), m
        """
        n = qT.shape[1]
        out = np.empty((n, 3))
        run_split(
            lambda start, stop: _kernels.chain_positions(
                qT, self.kinds, self.fixed_R, self.fixed_t, self.axes, self.end_t, out,
                start, stop,
            ),
            n, default_threads(n) if n_threads is None else n_threads, _kernels.BLOCK,
        )
        return out

    def poses(self, q: np.ndarray) -> np.ndarray:
        """End-frame pose in the root frame (maps end coordinates to root coordinates).

        Parameters
        ----------
        q : ndarray, shape (..., n_joints), rad, already validated

        Returns
        -------
        ndarray, shape (..., 4, 4)
        """
        flat = rows(np.asarray(q, dtype=np.float64))
        n = flat.shape[0]
        R = np.broadcast_to(self.end_R, (n, 3, 3))
        p = np.broadcast_to(self.end_t, (n, 3))
        for j in range(self.n_joints - 1, -1, -1):
            M = self.fixed_R[j] @ axis_rotations(self.axes[j], flat[:, j])  # (n, 3, 3)
            p = self.fixed_t[j] + (M @ p[:, :, None])[:, :, 0]
            R = M @ R
        out = np.zeros((n, 4, 4))
        out[:, :3, :3] = R
        out[:, :3, 3] = p
        out[:, 3, 3] = 1.0
        return out.reshape(q.shape[:-1] + (4, 4))


def axis_rotations(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rotation matrices about a unit ``axis`` (3,) by ``angle`` (n,), shape (n, 3, 3).

    Rodrigues: ``cos(q) I + sin(q) [a]x + (1 - cos(q)) a a^T``.
    """
    c = np.cos(angle)[:, None, None]
    s = np.sin(angle)[:, None, None]
    a0, a1, a2 = axis
    K = np.array([[0.0, -a2, a1], [a2, 0.0, -a0], [-a1, a0, 0.0]])
    return c * np.eye(3) + s * K + (1.0 - c) * np.outer(axis, axis)


def joint_origins_axes(
    chain: SerialChain, q: np.ndarray, rotation=None
) -> tuple[list, list, np.ndarray]:
    """Each active joint's origin and axis in the root frame, and the end point.

    Parameters
    ----------
    chain : SerialChain
    q : ndarray, shape (k,) or (n, k), rad
    rotation : callable, optional
        ``rotation(axis, angle) -> (3, 3) or (n, 3, 3)``; :func:`axis_rotations`
        by default (batches need it).

    Returns
    -------
    origins, axes : list of k ndarrays, each shape (3,) or (n, 3)
    p : ndarray, shape (3,) or (n, 3), m
        The end frame's origin.
    """
    rotation = axis_rotations if rotation is None else rotation
    if q.ndim == 1:
        R, t = np.eye(3), np.zeros(3)
    else:
        R, t = np.broadcast_to(np.eye(3), (q.shape[0], 3, 3)), np.zeros((q.shape[0], 3))
    origins, axes = [], []
    for k in range(chain.n_joints):
        t = t + R @ chain.fixed_t[k]
        R = R @ chain.fixed_R[k]
        origins.append(t)
        axes.append(R @ chain.axes[k])
        R = R @ rotation(chain.axes[k], q[..., k])
    return origins, axes, t + R @ chain.end_t

