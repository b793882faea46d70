"""The exhibition's schedule and playlists, without a window: a fake clock and fake builds."""

from __future__ import annotations

import itertools
import logging

import pytest

from freeform.engine.errors import ParameterError
from freeform.engine.params import Params
from freeform.sources import Source
from freeform.viewer.builder import BuildRequest, BuildResult
from freeform.viewer.exhibition.playlist import from_folder, from_seeds, parse_seeds
from freeform.viewer.exhibition.schedule import Exhibition


def result(item, ok=True):
    req = BuildRequest(item.source, Params(), tag=item)
    return BuildResult(1, req, Params(), error=None if ok else "broken: face 3")


def seeds_show(ex: Exhibition, now: float, fail=()):
    """One frame of the viewer's loop: request, build (instantly), maybe switch."""
    item = ex.next_request(now)
    if item is not None:
        ex.on_result(result(item, item.source.seed not in fail), now)
    return ex.due(now)


def test_designs_change_after_the_interval_and_fade_in():
    ex = Exhibition(from_seeds(Source(seed=5), None), interval_s=10.0, fade_s=2.0)
    shown = []
    for t in [i * 0.5 for i in range(61)]:  # 30 s
        r = seeds_show(ex, t)
        if r is not None:
            shown.append((t, r.request.source.seed))
    assert shown == [(0.0, 5), (10.0, 6), (20.0, 7), (30.0, 8)]
    assert ex.fade(30.0) == 0.0 and ex.fade(31.0) == pytest.approx(0.5) and ex.fade(33.0) == 1.0


def test_first_design_has_no_fade():
    ex = Exhibition(from_seeds(Source(), None), interval_s=5.0, fade_s=2.0)
    seeds_show(ex, 0.0)
    assert ex.fade(0.0) == 1.0


def test_a_slow_build_keeps_the_current_design_until_it_is_ready():
    ex = Exhibition(from_seeds(Source(), None), interval_s=1.0, fade_s=0.0)
    seeds_show(ex, 0.0)
    item = ex.next_request(0.1)  # building...
    assert ex.due(5.0) is None and ex.current.source.seed == 1
    ex.on_result(result(item), 6.0)
    assert ex.due(6.0).request.source.seed == 2


def test_failed_builds_are_logged_and_skipped(caplog):
    ex = Exhibition(from_seeds(Source(), [1, 2, 3, 4]), interval_s=1.0, fade_s=0.0)
    with caplog.at_level(logging.WARNING, "freeform.viewer"):
        shown = [r.request.source.seed for t in range(12) if (r := seeds_show(ex, t, {2, 3}))]
    assert shown[:4] == [1, 4, 1, 4]
    assert ex.skipped >= 4
    assert any("skipped" in m and "seed=2" in m and "broken: face 3" in m for m in caplog.messages)


def test_after_many_failures_in_a_row_the_schedule_waits(caplog):
    ex = Exhibition(from_seeds(Source(), None), interval_s=1.0, max_failures=3, retry_s=30.0)
    with caplog.at_level(logging.ERROR, "freeform.viewer"):
        for _ in range(5):
            seeds_show(ex, 0.0, fail=set(range(1, 100)))
    assert ex.skipped == 3 and ex.next_request(10.0) is None
    assert ex.next_request(30.0) is not None
    assert any("retrying in 30 s" in m for m in caplog.messages)


def test_skip_switches_as_soon_as_the_next_is_built():
    ex = Exhibition(from_seeds(Source(), None), interval_s=100.0, fade_s=0.0)
    seeds_show(ex, 0.0)
    assert seeds_show(ex, 1.0) is None
    ex.skip()
    assert seeds_show(ex, 1.5).request.source.seed == 2
    assert seeds_show(ex, 2.0) is None  # the skip was used up


def test_results_of_other_requests_are_ignored():
    ex = Exhibition(from_seeds(Source(), None))
    ex.next_request(0.0)
    stranger = next(from_seeds(Source(seed=99), None))
    ex.on_result(result(stranger), 0.0)
    assert ex.ready is None and ex.waiting is not None


def test_parse_seeds():
    assert parse_seeds("3:5") == [3, 4, 5]
    assert parse_seeds("9,2, 4") == [9, 2, 4]
    assert parse_seeds("7:") is None
    for bad in ("x", "5:2", "", "1:b"):
        with pytest.raises(ParameterError, match="--seeds"):
            parse_seeds(bad)


def test_seed_playlists_cycle_a_list_or_count_forever():
    items = list(itertools.islice(from_seeds(Source(points=77), [4, 9]), 5))
    assert [i.source.seed for i in items] == [4, 9, 4, 9, 4]
    assert [i.position for i in items] == [0, 1, 2, 3, 4]
    assert {i.source.points for i in items} == {77}
    up = itertools.islice(from_seeds(Source(seed=10), None), 3)
    assert [i.source.seed for i in up] == [10, 11, 12]


def test_folder_playlists_list_json_files_by_name_and_rescan(tmp_path):
    for name in ("b.json", "a.json", "notes.txt"):
        (tmp_path / name).write_text("{}")
    it = from_folder(tmp_path, Source())
    first = [next(it).source.complex for _ in range(2)]
    assert [p.rsplit("/", 1)[-1] for p in first] == ["a.json", "b.json"]
    (tmp_path / "c.json").write_text("{}")
    again = [next(it).source.complex.rsplit("/", 1)[-1] for _ in range(3)]
    assert again == ["a.json", "b.json", "c.json"]
    assert all(next(it).file_params for _ in range(2))


def test_folder_playlist_errors(tmp_path):
    with pytest.raises(ParameterError, match="no .json design files"):
        from_folder(tmp_path, Source())
    with pytest.raises(ParameterError, match="not a folder"):
        from_folder(tmp_path / "missing", Source())


def test_back_shows_the_design_before_and_then_the_current_one_again():
    ex = Exhibition(from_seeds(Source(seed=1), None), interval_s=10.0)
    shown = []

    def step(t):
        r = seeds_show(ex, t)
        if r is not None:
            shown.append(r.request.source.seed)

    for t in (0.0, 10.0, 20.0, 21.0):  # 1, 2, 3 shown; 4 built and waiting for its turn
        step(t)
    assert shown == [1, 2, 3] and ex.ready is not None
    assert ex.back()
    step(22.0)  # at once, not after the interval
    assert shown[-1] == 2
    assert ex.back()  # back twice: two designs back
    step(23.0)
    assert shown[-1] == 1
    assert not ex.back()  # nothing was shown before the first
    for t in (33.0, 43.0, 53.0):  # then forward again, the dropped 4 included
        step(t)
    assert shown == [1, 2, 3, 2, 1, 2, 3, 4]


def test_show_next_puts_items_before_the_rest_of_the_playlist():
    ex = Exhibition(from_seeds(Source(seed=1), None), interval_s=10.0)
    assert seeds_show(ex, 0.0).request.source.seed == 1
    extra = next(from_seeds(Source(seed=99), None))
    ex.show_next([extra])
    assert seeds_show(ex, 1.0).request.source.seed == 99  # at once
    assert seeds_show(ex, 11.0).request.source.seed == 2
