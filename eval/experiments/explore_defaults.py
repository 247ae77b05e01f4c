"""The exploration comparison's names and defaults (no heavy import: the CLI's help reads them)."""

#: The strategies compared by default (``--strategies``).
DEFAULT_STRATEGIES = ("random_motor", "random_goal", "learning_progress")
#: Every strategy the command accepts (interest models of :mod:`babbling.explore`).
STRATEGIES = (*DEFAULT_STRATEGIES, "discretized_progress", "gmm_progress")
#: The sensorimotor models the command accepts.
SENSORIMOTOR = ("nearest", "local_linear", "som_hebbian", "weighted_nearest")
#: The budget of motor executions per run (issue 18) and with ``--quick``.
BUDGET, QUICK_BUDGET = 20_000, 600
#: Evaluation targets and checkpoints per run, and with ``--quick``.
N_EVAL_TARGETS, QUICK_N_EVAL_TARGETS = 200, 40
CHECKPOINTS, QUICK_CHECKPOINTS = 20, 6

__all__ = ["BUDGET", "CHECKPOINTS", "DEFAULT_STRATEGIES", "N_EVAL_TARGETS", "QUICK_BUDGET",
           "QUICK_CHECKPOINTS", "QUICK_N_EVAL_TARGETS", "SENSORIMOTOR", "STRATEGIES"]
