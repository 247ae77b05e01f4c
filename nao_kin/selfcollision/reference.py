"""The reference: coal's distances per posture (``pin.computeDistances``) on the same pairs.

:class:`~nao_kin.selfcollision.CollisionPairs` registers its pairs in the
GeometryModel it read; ``pin.computeDistances`` places every object
(``updateGeometryPlacements``) and asks coal for each registered pair's
distance on the URDF's own shapes (true cylinders and boxes, not our capsule
and separating-axis bounds). One Python loop over postures: slow, and
independent of the compiled kernel it checks.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from nao_kin.body import Body, as_body
from nao_kin.selfcollision import collision_pairs


def pair_distances(body: Body, q_arm: np.ndarray, q_head: np.ndarray | None = None,
                   include_head: bool = True) -> np.ndarray:
    """coal's distance of every self-collision pair at each posture.

    Parameters
    ----------
    body : Body
    q_arm : ndarray, shape (n, n_arm), rad, within the limits
    q_head : ndarray, shape (n, n_head), rad, or None (the head at 0)
    include_head : bool

    Returns
    -------
    ndarray, shape (n, n_pairs), m
        Columns in ``collision_pairs(body, include_head).pairs`` order;
        negative where the shapes overlap.
    """
    body = as_body(body)
    pairs = collision_pairs(body, include_head)
    gm = pairs.geometry_model
    q_arm = body.check_arm(q_arm)
    if body.has_head:
        q_head = np.zeros((len(q_arm), body.n_head)) if q_head is None else q_head
    q_full = body.full_configuration(q_arm, q_head if body.has_head else None)
    wanted = {(gm.getGeometryId(a), gm.getGeometryId(b)) for a, b in pairs.pairs}
    order = [k for k, cp in enumerate(gm.collisionPairs) if (cp.first, cp.second) in wanted]
    index = {(gm.collisionPairs[k].first, gm.collisionPairs[k].second): k for k in order}
    columns = [index[(gm.getGeometryId(a), gm.getGeometryId(b))] for a, b in pairs.pairs]
    data, gdata = body.model.createData(), gm.createData()
    out = np.empty((len(q_full), len(columns)))
    for i, q in enumerate(q_full):
        pin.computeDistances(body.model, data, gm, gdata, q)
        for c, k in enumerate(columns):
            out[i, c] = gdata.distanceResults[k].min_distance
    return out


def min_distance(body: Body, q_arm: np.ndarray, q_head: np.ndarray | None = None,
                 include_head: bool = True) -> np.ndarray:
    """coal's smallest pair distance per posture, shape ``(n,)``, m."""
    return pair_distances(body, q_arm, q_head, include_head).min(axis=1)


__all__ = ["min_distance", "pair_distances"]
