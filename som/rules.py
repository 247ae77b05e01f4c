"""The named options of the Hebbian association: activations, learning rules, link scopes.

Each option is a name (validated against these lists) and, where the
compiled kernels need it, the code :mod:`som._kernels` uses. Sources:

- ``activation`` ``A(d)`` of a unit at distance ``d`` from the input:
  ``"tanh"``, ``1 / (1 + tanh d)``, the paper's (section 3.2), in (1/2, 1];
  ``"authors_tanh"``, ``1 / (1 + 2 tanh |d|)``, the choice of the authors'
  own public SOM library (guidoschillaci/SOMs; a fact about it, none of its
  code), in (1/3, 1]; ``"gaussian"``, ``exp(-d^2 / (2 width^2))``; and
  ``"constant"``, 1 (links count co-wins).
- ``hebbian_rule``: ``"positive"``, ``L_ij += eta_h a_i b_j`` (the paper's
  rule, also the authors' library's default: links only grow); ``"oja"``,
  Oja's rule ``L_ij += eta_h b_j (a_i - b_j L_ij)`` (an option of the authors'
  library), whose decay term keeps every link below ``max a / min b``.
  ``a_i`` and ``b_j`` are the input and output units' activations (times
  their neighbourhood factors with ``link_scope="neighborhood"``).
- ``link_scope``: ``"winners"``, only the two winners' link learns (the paper,
  and the authors' library's default); ``"neighborhood"``, every pair of units
  learns, each weighted by its map's current neighbourhood around its winner
  (the winners-and-neighbours variant of the authors' library).
- ``link_normalization`` (after training): ``"none"``, ``"row"``, ``"column"``.
"""

from __future__ import annotations

from som import _kernels as K

#: Activation name -> kernel code.
ACTIVATIONS = {"authors_tanh": K.ACT_AUTHORS_TANH, "constant": K.ACT_CONSTANT,
               "gaussian": K.ACT_GAUSSIAN, "tanh": K.ACT_TANH}
#: Hebbian learning rules.
HEBBIAN_RULES = ("oja", "positive")
#: Which units' links learn each iteration.
LINK_SCOPES = ("neighborhood", "winners")
#: What ``links_`` are after training.
LINK_NORMALIZATIONS = ("column", "none", "row")

__all__ = ["ACTIVATIONS", "HEBBIAN_RULES", "LINK_NORMALIZATIONS", "LINK_SCOPES"]
