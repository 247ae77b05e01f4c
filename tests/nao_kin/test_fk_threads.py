"""Batched FK split over threads: the same bytes for any thread count and in any process."""

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import numba
import numpy as np
import pytest

from nao_kin import _kernels
from nao_kin._split import MIN_SAMPLES_PER_THREAD, default_threads, ranges

ROOT = Path(__file__).resolve().parents[2]
N = 2 * MIN_SAMPLES_PER_THREAD + 3 * _kernels.BLOCK + 17  # two threads' worth, a ragged end

DIGEST = """
import hashlib, numpy as np
from nao_kin import NaoModel
nao = NaoModel.load()
q = np.random.default_rng(5).uniform(nao.arm_lower, nao.arm_upper, ({n}, 4))
print(hashlib.sha256(nao.hand_position(q).tobytes()).hexdigest())
"""


@pytest.fixture(scope="module")
def arm_q(nao):
    return np.random.default_rng(5).uniform(nao.arm_lower, nao.arm_upper, (N, 4))


@pytest.fixture(scope="module")
def one_thread(nao, arm_q):
    return nao.chain(nao.hand_frame).positions_transposed(np.ascontiguousarray(arm_q.T), 1)


@pytest.mark.parametrize("n_threads", [2, 3, 7])
def test_same_bytes_for_any_thread_count(nao, arm_q, one_thread, n_threads):
    chain = nao.chain(nao.hand_frame)
    split = chain.positions_transposed(np.ascontiguousarray(arm_q.T), n_threads)
    assert split.tobytes() == one_thread.tobytes()


def test_each_sample_as_computed_alone(nao, arm_q, one_thread):
    # a sample's bytes do not depend on the batch around it (block position, batch size)
    picks = [0, 1, 255, 256, MIN_SAMPLES_PER_THREAD + 1, N - 1]
    alone = np.array([nao.hand_position(arm_q[i]) for i in picks])
    assert alone.tobytes() == one_thread[picks].tobytes()


def test_default_path_splits_and_matches(nao, arm_q, one_thread):
    assert default_threads(N) == min(2, numba.config.NUMBA_NUM_THREADS)
    assert default_threads(MIN_SAMPLES_PER_THREAD - 1) == 1
    assert nao.hand_position(arm_q).tobytes() == one_thread.tobytes()


def test_same_bytes_in_fresh_processes_with_one_and_two_threads(nao, arm_q, one_thread):
    expected = hashlib.sha256(one_thread.tobytes()).hexdigest()
    for threads in ("1", "2"):
        env = {**os.environ, "PYTHONPATH": str(ROOT), "NUMBA_NUM_THREADS": threads}
        out = subprocess.run([sys.executable, "-c", DIGEST.format(n=N)], env=env, cwd=ROOT,
                             capture_output=True, text=True, check=True)
        assert out.stdout.strip() == expected, threads


def test_limit_count_is_the_same_split(nao, arm_q):
    q = arm_q.copy()
    q[[3, MIN_SAMPLES_PER_THREAD + 9, N - 1], [0, 2, 3]] = [9.0, np.nan, -9.0]
    qT = np.empty((4, N))
    bad = _kernels.transpose_count_outside(q, nao.arm_lower, nao.arm_upper, 1e-9, qT)
    assert bad == 3
    np.testing.assert_array_equal(qT, q.T)


@pytest.mark.parametrize("n, n_threads", [(0, 2), (1, 4), (255, 2), (257, 2), (N, 2), (N, 5),
                                          (1000, 64)])
def test_ranges_cover_the_batch_on_block_boundaries(n, n_threads):
    parts = ranges(n, n_threads, _kernels.BLOCK)
    assert 1 <= len(parts) <= n_threads
    assert parts[0][0] == 0 and parts[-1][1] == n
    assert all(a % _kernels.BLOCK == 0 and a < b for a, b in parts if n)
    assert all(b == a2 for (_, b), (a2, _) in zip(parts, parts[1:], strict=False))
