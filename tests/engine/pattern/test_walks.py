"""The compiled walks equal the numpy/scipy formulations they replaced, on random inputs."""

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, dijkstra

from freeform.engine.pattern import walks


def random_links(n, rng):
    """Ends 0..2n-1 of n segments, joined in random pairs, some left free."""
    ends = rng.permutation(2 * n)
    k = (2 * n * 3 // 4) // 2 * 2
    link = np.full(2 * n, -1, np.int64)
    a, b = ends[:k:2], ends[1:k:2]
    link[a], link[b] = b, a
    return link


def _chains_by_definition(link):
    """walk_chains' result spelled out: components by scipy (numbered by lowest segment), each
    walked from its lowest free end, or (closed) from its lowest segment's start end."""
    n = len(link) // 2
    lk = np.flatnonzero(link >= 0)
    g = coo_matrix((np.ones(len(lk)), (lk // 2, link[lk] // 2)), shape=(n, n))
    n_str, label = connected_components(g, directed=False)
    out, length, has_free = [], [], []
    for t in range(n_str):
        segs = np.flatnonzero(label == t)
        ends = np.concatenate([2 * segs, 2 * segs + 1])
        free = ends[link[ends] < 0]
        h = int(free.min()) if len(free) else 2 * int(segs.min())
        d, k0 = h, len(out)
        while True:
            out.append(d)
            x = int(link[d ^ 1])
            if x < 0 or x // 2 == h // 2:
                break
            d = x
        length.append(len(out) - k0)
        has_free.append(len(free) > 0)
    return out, length, has_free


@pytest.mark.parametrize("seed", range(6))
def test_walk_chains_lists_each_strand_from_its_head(seed):
    rng = np.random.default_rng(seed)
    n = 500
    link = random_links(n, rng)
    if seed % 2:  # only closed strands: every end joined
        link = random_links(n, rng)
        free = np.flatnonzero(link < 0)
        link[free[0::2]], link[free[1::2]] = free[1::2], free[0::2]
    d, length, has_free = walks.walk_chains(link)
    want_d, want_len, want_free = _chains_by_definition(link)
    assert d.tolist() == want_d
    assert length.tolist() == want_len
    assert has_free.tolist() == want_free
    assert sorted((d // 2).tolist()) == list(range(n))  # every segment once


def _depth_parity(n: int, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(n,) int64: the parity of each node's distance from its component's lowest node in the
    undirected graph with edges u[i]–v[i] (scipy's components and shortest paths)."""
    g = coo_matrix((np.ones(len(u)), (u, v)), shape=(n, n)).tocsr()
    _, lab = connected_components(g, directed=False)
    out = np.empty(n, np.int64)
    for c in np.unique(lab):
        nodes = np.flatnonzero(lab == c)
        d = dijkstra(g, directed=False, indices=nodes.min(), unweighted=True)[nodes]
        out[nodes] = d.astype(np.int64) % 2
    return out


@pytest.mark.parametrize("seed", range(5))
def test_edge_parity_is_bfs_depth_parity_from_each_components_lowest_node(seed):
    rng = np.random.default_rng(seed)
    n = 300
    u, v = rng.integers(0, n, 280), rng.integers(0, n, 280)
    assert np.array_equal(walks.edge_parity(n, u, v), _depth_parity(n, u, v))


def test_match_twins_finds_the_reverse_edge_or_none():
    rng = np.random.default_rng(4)
    pairs = rng.permutation(np.array([(i, j) for i in range(30) for j in range(30) if i != j]))
    a, b = pairs[:500, 0], pairs[:500, 1]
    twin, dup = walks.match_twins(a, b, 30)
    assert dup == -1
    index = {(x, y): i for i, (x, y) in enumerate(zip(a.tolist(), b.tolist(), strict=True))}
    want = [index.get((y, x), -1) for x, y in zip(a.tolist(), b.tolist(), strict=True)]
    assert twin.tolist() == want


def test_match_twins_reports_a_repeated_edge():
    twin, dup = walks.match_twins(np.array([0, 1, 0]), np.array([1, 0, 1]), 2)
    assert dup == 2


@pytest.mark.parametrize("seed", range(4))
def test_alternate_equals_the_edge_list_colouring(seed):
    # random passes on random strands (not a drawing: conflicts happen), against the
    # breadth-first colouring of the constraints as an edge list (scipy's shortest paths)
    rng = np.random.default_rng(seed)
    n_str, npass = 12, 80
    strand = rng.integers(0, n_str, npass)
    closed = rng.random(n_str) < 0.5
    order = np.lexsort((rng.permutation(npass), strand))
    ps = strand[order]
    same = ps[1:] == ps[:-1]
    starts = np.flatnonzero(np.concatenate([[True], ps[1:] != ps[:-1]]))
    ends = np.concatenate([starts[1:], [len(ps)]]) - 1
    wrap = closed[ps[starts]] & (ends > starts)
    u = np.concatenate([order[:-1][same], order[ends[wrap]], np.arange(0, npass, 2)])
    v = np.concatenate([order[1:][same], order[starts[wrap]], np.arange(1, npass, 2)])
    want = _depth_parity(npass, u, v)
    colour, conflicts = walks.alternate(order, strand, closed)
    assert np.array_equal(colour, want)
    assert conflicts == int((want[u] == want[v]).sum())
