"""SOM training: the paper's pair of maps with Hebbian links against MiniSom.

Data: synthetic babbling of the four arm joints the paper used (uniform
within the Nao's limits) and the hand position they give (a closed-form
chain with the Nao's link lengths, metres), 74,143 training samples as in the
paper and a separate test set. Kept inside this module so that the benchmark
depends on ``som`` alone.

Row 1 (the issue's goal): our ``HebbianAssociation.fit`` (two 15x15 maps, 20,000
online iterations, Hebbian links) against MiniSom's ``train_random`` training
the same two maps (no links) from the same initial weights on the same 20,000
drawn samples, with MiniSom set up to compute the same rule: its Gaussian with
``sigma * sqrt(pi)`` is the paper's ``exp(-d^2 / (2 pi sigma^2))``, and its decay
callables return our hold-then-anneal schedule. The two runs differ only in
the order in which MiniSom shuffles the samples.

Row 2: batch training (10 epochs over the whole training set) against online
training given the same number of sample presentations.
"""

from __future__ import annotations

import numpy as np

from eval.bench._core import BenchRow, best_time_s

NAME = "som"

# LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll limits (rad), NAO_FACTS.md.
_LIMITS = np.array([[-2.0857, 2.0857], [-0.3142, 1.3265], [-2.0857, 2.0857], [-1.5446, -0.0349]])


def _rot(axis: int, angle: np.ndarray) -> np.ndarray:
    """Rotation matrices about x (0), y (1) or z (2), shape (n, 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R = np.zeros(angle.shape + (3, 3))
    R[:, axis, axis] = 1.0
    R[:, i, i], R[:, j, j], R[:, i, j], R[:, j, i] = c, c, -s, s
    return R


def arm_data(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Hand positions (n, 3) in metres and arm postures (n, 4) in radians."""
    q = rng.uniform(_LIMITS[:, 0], _LIMITS[:, 1], size=(n, 4))
    shoulder = np.array([0.0, 0.098, 0.100])
    R1 = _rot(1, q[:, 0]) @ _rot(2, q[:, 1])
    R2 = R1 @ _rot(0, q[:, 2]) @ _rot(2, q[:, 3])
    elbow = shoulder + R1 @ np.array([0.105, 0.015, 0.0])
    hand = elbow + R2 @ np.array([0.05595 + 0.05775, 0.0, -0.01231])
    return hand, q


def _minisom_class():
    try:
        from minisom import MiniSom
    except ImportError as exc:
        from eval.errors import EvalError

        raise EvalError(
            "the som benchmark compares against MiniSom, which is not installed; "
            "install the bench extra: pip install 'nao-pointing[bench]'"
        ) from exc
    return MiniSom


def _minisom_pair(maps, X: np.ndarray, Y: np.ndarray, idx: np.ndarray, inits):
    """A function that trains two MiniSoms set up like ``maps`` on ``X[idx]`` and ``Y[idx]``."""
    from som import annealed

    MiniSom = _minisom_class()
    built = []
    for m, data, w0 in zip(maps, (X, Y), inits, strict=True):
        steps = np.arange(m.n_iterations)
        eta = annealed(m.learning_rate, m.learning_rate_end, m.n_iterations, steps, m.anneal_start)
        sig = np.sqrt(np.pi) * annealed(m.sigma, m.sigma_end, m.n_iterations, steps,
                                        m.anneal_start)
        ms = MiniSom(m.rows, m.cols, data.shape[1], sigma=float(sig[0]),
                     learning_rate=m.learning_rate, neighborhood_function="gaussian",
                     topology="rectangular", random_seed=0,
                     decay_function=lambda lr, t, T, eta=eta: eta[t])
        # MiniSom only takes named sigma decays; this callable gives it ours.
        ms._sigma_decay_function = lambda s, t, T, sig=sig: sig[t]
        built.append((ms, np.ascontiguousarray(data[idx]), w0.reshape(m.rows, m.cols, -1)))

    def train() -> list:
        for ms, data, w0 in built:
            ms._weights = w0.copy()
            ms.train_random(data, data.shape[0])
        return [ms for ms, _, _ in built]

    return train


def _pair(n_iterations: int, size: int, training: str = "online", n_epochs: int = 10):
    from som import HebbianAssociation, SelfOrganizingMap

    maps = [SelfOrganizingMap(size, size, n_iterations=n_iterations, random_state=seed,
                              training=training, n_epochs=n_epochs) for seed in (1, 2)]
    return HebbianAssociation(*maps, random_state=0)


def _qe(model, X_test: np.ndarray, Y_test: np.ndarray) -> tuple[float, float]:
    return (model.input_map.quantization_error(X_test),
            model.output_map.quantization_error(Y_test))


def run(quick: bool) -> list[BenchRow]:
    """Time the paper's configuration against MiniSom, and batch against online."""
    from som import PAPER_TRAINING, MapSize
    from som.init import initial_weights

    n_train, n_test, n_it, size = ((3000, 1000, 1000, 5) if quick else
                                   (74143, 20000, PAPER_TRAINING.n_iterations, 15))
    repeat = 1 if quick else 5
    rng = np.random.default_rng(2012)
    X, Y = arm_data(n_train, rng)
    X_test, Y_test = arm_data(n_test, rng)

    for training in ("online", "batch"):  # compile (or load the cached kernels)
        _pair(50, size, training=training, n_epochs=1).fit(X[:200], Y[:200])
    model = _pair(n_it, size)
    t_ours = best_time_s(lambda: model.fit(X, Y), repeat=repeat)
    qe_ours = _qe(model, X_test, Y_test)

    idx = np.random.default_rng(0).integers(0, n_train, size=n_it)  # the draws fit made
    inits = [initial_weights(D, m.grid, m.init, np.random.default_rng(m.random_state))
             for D, m in ((X, model.input_map), (Y, model.output_map))]
    train_minisom = _minisom_pair((model.input_map, model.output_map), X, Y, idx, inits)
    t_mini = best_time_s(train_minisom, repeat=1 if quick else 2)
    mini = train_minisom()
    qe_mini = tuple(float(ms.quantization_error(D))
                    for ms, D in zip(mini, (X_test, Y_test), strict=True))
    qe_ok = all(o <= 1.02 * m for o, m in zip(qe_ours, qe_mini, strict=True))
    ratio = t_mini / t_ours
    label = MapSize(size, size).label
    rows = [BenchRow(
        name=f"SOM pair {label} + Hebbian, {n_it:,} it", unit="iterations",
        ours="som.HebbianAssociation.fit (numba, 2 maps + links)", ours_per_s=n_it / t_ours,
        baseline="MiniSom train_random, 2 maps, no links", baseline_per_s=n_it / t_mini,
        goal=">= 20x, QE <= 1.02 x MiniSom's", goal_met=bool(ratio >= 20.0 and qe_ok),
        extra={"ours_s": t_ours, "minisom_s": t_mini,
               "qe_input_ours_m": qe_ours[0], "qe_input_minisom_m": qe_mini[0],
               "qe_output_ours_rad": qe_ours[1], "qe_output_minisom_rad": qe_mini[1],
               "n_train": n_train, "n_test": n_test},
    )]

    n_epochs = 2 if quick else 10
    batch = _pair(n_it, size, training="batch", n_epochs=n_epochs)
    t_batch = best_time_s(lambda: batch.fit(X, Y), repeat=1 if quick else 2)
    online = _pair(n_epochs * n_train, size)
    t_online = best_time_s(lambda: online.fit(X, Y), repeat=1)
    presentations = n_epochs * n_train
    qe_b, qe_o = _qe(batch, X_test, Y_test), _qe(online, X_test, Y_test)
    rows.append(BenchRow(
        name=f"SOM pair {label}, batch vs online, {presentations:,} presentations",
        unit="presentations",
        ours=f"training='batch', {n_epochs} epochs", ours_per_s=presentations / t_batch,
        baseline=f"training='online', {presentations:,} it",
        baseline_per_s=presentations / t_online,
        goal="faster at equal presentations", goal_met=bool(t_batch < t_online),
        extra={"batch_s": t_batch, "online_s": t_online,
               "qe_input_batch_m": qe_b[0], "qe_input_online_m": qe_o[0],
               "qe_output_batch_rad": qe_b[1], "qe_output_online_rad": qe_o[1]},
    ))
    return rows
