"""Head gaze: the head angles that put a point on the camera's optical axis.

- :mod:`nao_kin.gaze.closed_form`: the Nao's closed form (:class:`GazeGeometry`,
  :func:`look_at`), for a yaw-z then pitch-y head whose axes meet.
- :mod:`nao_kin.gaze.numeric`: numba kernels for any two-joint pan/tilt head
  read off a :class:`~nao_kin.chain.SerialChain` (:func:`head_pose_chain`,
  :func:`look_at_chain`, scalar and callable from other numba code) and the
  batched :func:`look_at_numeric`.
"""

from nao_kin.gaze.closed_form import GazeGeometry, look_at
from nao_kin.gaze.numeric import head_pose_chain, look_at_chain, look_at_numeric

__all__ = ["GazeGeometry", "head_pose_chain", "look_at", "look_at_chain", "look_at_numeric"]
