"""strands._list_rank against a plain walk along each chain (random unions of chains)."""

import numpy as np
import pytest

from freeform.engine.strands import _list_rank


def walk(succ, heads):
    out = np.full(len(succ), -1)
    for h in np.flatnonzero(heads):
        k, x = 0, h
        while x >= 0:
            out[x] = k
            k, x = k + 1, succ[x]
    return out


@pytest.mark.parametrize("seed", range(6))
def test_ranks_are_distances_from_the_head(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 400))
    perm = rng.permutation(n)
    cuts = (
        np.sort(
            rng.choice(np.arange(1, n), size=min(n - 1, int(rng.integers(0, 30))), replace=False)
        )
        if n > 1
        else []
    )
    succ = np.full(n, -1)
    heads = np.zeros(n, bool)
    for chain in np.split(perm, cuts):
        succ[chain[:-1]] = chain[1:]
        heads[chain[0]] = rng.random() < 0.8  # some chains have no head: ranks -1
    assert np.array_equal(_list_rank(succ, heads), walk(succ, heads))


def test_no_heads_no_ranks():
    assert _list_rank(np.array([1, -1, -1]), np.zeros(3, bool)).tolist() == [-1, -1, -1]
