"""Self-collision: whether the babbling arm comes within a safety margin of the rest of the body.

The pairs (:class:`CollisionPairs`) come from the URDF's collision geometry
through Pinocchio's GeometryModel: every object moved by an arm joint against
every object that is not, neighbours along the chain left out. The compiled
kernel (:mod:`nao_kin.selfcollision._kernel`) computes, per frame, a lower
bound on each pair's distance (exact for spheres, capsules and sphere-box;
a cylinder is checked through the capsule around it and its bounding box,
box-box by the separating axes): a posture is flagged when the bound is
``<= margin_m``, so the test is **conservative**: it never misses a pair coal
finds within the margin, and it may flag one whose true distance lies a
little beyond it (off a cylinder's rim, or two boxes edge to edge; the tests
state how far).
:mod:`nao_kin.selfcollision.reference` is coal's answer on the same
GeometryModel and pairs, which the tests compare it with.

- :func:`min_distance`: postures in, the smallest pair distance (lower bound) and its pair;
- :func:`in_collision`: whether it is within the margin;
- :func:`segment_samples`: how finely a straight joint-space segment must be
  sampled so that checking the samples with ``margin_m`` guarantees the whole
  segment stays more than ``margin_m - tolerance_m`` away.
"""

from __future__ import annotations

import weakref

import numpy as np

from nao_kin._split import default_threads, run_split
from nao_kin.body import Body, as_body
from nao_kin.errors import InputError
from nao_kin.selfcollision import _kernel
from nao_kin.selfcollision.shapes import CollisionPairs

#: Safety margin (m): the real Nao's arm-collision protection (ALMotion
#: ``setCollisionProtectionEnabled``) stops the arm short of the body; we keep
#: 10 mm, about the play of the Nao's arm joints at the hand (0.05 rad x 0.2 m)
#: and the rounding of its shells our primitives leave out.
MARGIN_M = 0.010
#: How far a continuous segment may come closer than its checked samples (m).
TOLERANCE_M = 0.005
#: Frames per chunk: bounds the shapes' points in memory (n_points x 24 bytes a frame).
CHUNK = 1 << 16
#: Frames per block (split boundaries are multiples of it).
BLOCK = 256

_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def collision_pairs(body: Body, include_head: bool = True) -> CollisionPairs:
    """``body``'s :class:`CollisionPairs`, read once per body and kept while the body lives.

    ``include_head=False``: without the objects the head joints move.
    """
    body = as_body(body)
    found = _CACHE.setdefault(body, {})
    if include_head not in found:
        found[include_head] = CollisionPairs.from_body(body, include_head)
    return found[include_head]


def min_distance_transposed(pairs: CollisionPairs, qT_arm: np.ndarray,
                            qT_head: np.ndarray | None, margin_m: float = MARGIN_M
                            ) -> tuple[np.ndarray, np.ndarray]:
    """The smallest pair distance per frame, from checked postures one column per frame.

    Parameters
    ----------
    pairs : CollisionPairs
    qT_arm : ndarray, shape (n_arm, n), rad, within the limits
    qT_head : ndarray, shape (n_head, n), rad, or None when no checked object
        moves with the head (``pairs.moved_by_head`` False)
    margin_m : float
        Pairs whose bounding spheres are farther apart than this are skipped.

    Returns
    -------
    distance_m : ndarray, shape (n,), m
        Lower bound of the smallest distance; ``inf`` where every pair was skipped.
    pair : ndarray of int64, shape (n,)
        Index into ``pairs.pairs``, -1 where every pair was skipped.
    """
    if pairs.moved_by_head and qT_head is None:
        raise InputError("a checked object moves with the head: give the head postures")
    n = qT_arm.shape[1]
    dist = np.empty(n)
    which = np.empty(n, dtype=np.int64)
    for a in range(0, n, CHUNK):
        b = min(a + CHUNK, n)
        pts = pairs.points(np.ascontiguousarray(qT_arm[:, a:b]),
                           None if qT_head is None else np.ascontiguousarray(qT_head[:, a:b]))
        d, w = dist[a:b], which[a:b]
        run_split(lambda s, e, pts=pts, d=d, w=w: _kernel.min_distances(
            pts, pairs.kinds, pairs.firsts, pairs.sizes, pairs.pair_a, pairs.pair_b,
            float(margin_m), d, w, s, e), b - a, default_threads(b - a), BLOCK)
    return dist, which


def min_distance(body: Body, q_arm: object, q_head: object | None = None,
                 margin_m: float = MARGIN_M, include_head: bool = True
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The smallest self-collision pair distance (a lower bound) per posture.

    Parameters
    ----------
    body : Body
    q_arm : array-like, shape (..., n_arm), rad, within the arm limits
    q_head : array-like, shape (..., n_head), rad, or None (the head at 0)
    margin_m : float
        Pairs farther apart than this are skipped (``inf``).
    include_head : bool
        False leaves out the head's objects (:func:`collision_pairs`).

    Returns
    -------
    distance_m : ndarray, shape (...), m
    pair : ndarray of int64, shape (...)
        Index into ``collision_pairs(body).pairs``, -1 where all were skipped.

    Raises
    ------
    InputError, JointLimitError
    """
    body = as_body(body)
    q_arm = body.check_arm(q_arm)
    lead = q_arm.shape[:-1]
    qT_arm = np.ascontiguousarray(q_arm.reshape(-1, body.n_arm).T)
    qT_head = None
    if body.has_head:
        q_head = np.zeros(body.n_head) if q_head is None else body.check_head(q_head)
        try:
            q_head = np.broadcast_to(q_head, lead + (body.n_head,))
        except ValueError:
            raise InputError(f"q_head {q_head.shape} does not broadcast to q_arm's "
                             f"leading axes {lead}") from None
        qT_head = np.ascontiguousarray(q_head.reshape(-1, body.n_head).T)
    pairs = collision_pairs(body, include_head)
    d, w = min_distance_transposed(pairs, qT_arm, qT_head if pairs.moved_by_head else None,
                                   margin_m)
    return d.reshape(lead), w.reshape(lead)


def in_collision(body: Body, q_arm: object, q_head: object | None = None,
                 margin_m: float = MARGIN_M, include_head: bool = True) -> np.ndarray:
    """Whether any self-collision pair is within ``margin_m`` (conservative), shape (...)."""
    return min_distance(body, q_arm, q_head, margin_m, include_head)[0] <= margin_m


def lever_arms_m(body: Body, include_head: bool = True) -> np.ndarray:
    """Per arm joint, an upper bound on how far any point of an arm shape lies from it (m).

    Returns
    -------
    ndarray, shape (n_arm,), m
        For joint ``k``: over the arm shapes beyond it, the sum of the link
        offsets from joint ``k`` to the shape's reference point plus the
        shape's extent (radius, or the box's half diagonal). It holds at every
        posture (triangle inequality), so a posture change ``dq`` moves no
        point of an arm shape by more than ``sum_k lever_k |dq_k|``.
    """
    pairs = collision_pairs(body, include_head)
    lever = np.zeros(body.n_arm)
    for s in range(len(pairs.kinds)):
        kind, first, size = pairs.kinds[s], pairs.firsts[s], pairs.sizes[s]
        ends = [first] if kind != _kernel.CAPSULE else [first, first + 1]
        extent = (float(np.linalg.norm(size)) if kind in (_kernel.BOX, _kernel.CYLINDER)
                  else float(size[0]))
        for e in ends:
            chain, side = pairs._point_chains[e]
            if side != "arm":
                continue
            links = np.linalg.norm(chain.fixed_t, axis=1) if chain.n_joints else np.zeros(0)
            for k in range(chain.n_joints):
                reach = float(links[k + 1:].sum() + np.linalg.norm(chain.end_t)) + extent
                lever[k] = max(lever[k], reach)
    return lever


def segment_samples(lever_m: np.ndarray, dq_rad: np.ndarray,
                    tolerance_m: float = TOLERANCE_M) -> np.ndarray:
    """Samples per straight joint-space segment, ends included, shape (m,).

    Between two samples ``1/(n-1)`` of the segment apart, no point moves more
    than ``sum_k lever_k |dq_k| / (n - 1)``; every posture of the segment is
    within half of that of a sample, so ``n`` is chosen to make that half at
    most ``tolerance_m``.

    Parameters
    ----------
    lever_m : ndarray, shape (n_arm,), m (:func:`lever_arms_m`)
    dq_rad : ndarray, shape (m, n_arm), rad: each segment's displacement
    tolerance_m : float
    """
    sweep = np.abs(dq_rad) @ lever_m
    return 2 + np.floor(sweep / (2.0 * tolerance_m)).astype(np.int64)


__all__ = ["MARGIN_M", "TOLERANCE_M", "CollisionPairs", "collision_pairs", "in_collision",
           "lever_arms_m", "min_distance", "min_distance_transposed", "segment_samples"]
