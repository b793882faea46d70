"""Progress reports: the engine's stages reach a listener; outside a listening block (or in
another thread) they go nowhere."""

import threading

from freeform.engine import progress as EP
from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_structure


def test_stages_reach_the_listener_in_order():
    got = []
    with EP.listening(lambda *a: got.append(a)):
        build_structure(delaunay(200, seed=1))
    stages = [g[0] for g in got]
    assert stages.index("radii") < stages.index("layout") < stages.index("strands")
    strands = [g for g in got if g[0] == "strands"]
    assert [g[1] for g in strands] == [0, 1, 2, 3] and all(g[2] == 3 for g in strands)
    assert [g[1] for g in got if g[0] == "radii"] == sorted(g[1] for g in got if g[0] == "radii")


def test_every_stage_of_a_design_reports_in_order_from_start_to_end():
    got = []
    with EP.listening(lambda *a: got.append(a)):
        build_structure(delaunay(300, seed=2))
    order = []
    for g in got:
        if not order or order[-1] != g[0]:
            order.append(g[0])
    # each stage once, in pipeline order, and no stage interleaved with another
    assert order == ["complex", "radii", "layout", "patch", "motifs", "strands"]
    for stage in ("complex", "patch", "motifs"):
        done = [(g[1], g[2]) for g in got if g[0] == stage]
        assert done == [(0, 3), (1, 3), (2, 3), (3, 3)], stage


def test_reports_outside_a_listening_block_go_nowhere():
    got = []
    with EP.listening(lambda *a: got.append(a)):
        pass
    EP.report("radii", 1)
    assert got == []


def test_listening_is_per_thread():
    got = []

    def work():
        EP.report("strands", 1, 3)  # another thread: not the main thread's listener

    with EP.listening(lambda *a: got.append(a)):
        t = threading.Thread(target=work)
        t.start()
        t.join()
        EP.report("layout", 1, 2)
    assert got == [("layout", 1, 2, "")]
