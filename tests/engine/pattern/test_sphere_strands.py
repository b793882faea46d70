"""The faces of the arrangement on the sphere: cycles of a permutation, checked by walking it."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.pattern.sphere.strands import cycles


@pytest.mark.parametrize("m", [0, 1, 2, 7, 300, 5000])
def test_cycles_list_every_cycle_once_from_its_lowest_element(m):
    succ = np.random.default_rng(m).permutation(m)
    order, label, ptr = cycles(succ)
    assert sorted(order.tolist()) == list(range(m))
    heads = []
    for f in range(len(ptr) - 1):
        c = order[ptr[f] : ptr[f + 1]].tolist()
        walk = [c[0]]
        while succ[walk[-1]] != c[0]:
            walk.append(int(succ[walk[-1]]))
        assert c == walk and c[0] == min(c)  # in succession, from the lowest element
        assert (label[c] == f).all()
        heads.append(c[0])
    assert heads == sorted(heads)  # numbered by their lowest element


def test_long_cycles_and_fixed_points():
    succ = np.concatenate([np.roll(np.arange(1000), -1), [1000, 1001]])
    order, label, ptr = cycles(succ)
    assert ptr.tolist() == [0, 1000, 1001, 1002] and order.tolist() == list(range(1002))
    assert label.tolist() == [0] * 1000 + [1, 2]  # the long cycle, then each fixed point
