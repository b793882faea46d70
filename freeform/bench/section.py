"""A section of ``freeform bench``: what it measures and how it prints.

Every section is a :class:`Section`; ``freeform.bench.run.SECTIONS`` lists them in the order of
the report. To add a benchmark, write its measurement (``quick`` → rows) and its table (rows →
lines) in a module of this package and add one entry there. The viewer's own sections
(:mod:`freeform.viewer.bench`) use the same record and are passed to ``run_bench`` by the
command line: the benchmarks sit below the viewer and never import it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Section:
    """One part of the report: ``measure(quick)`` returns the keys it adds to the results (the
    ``--json`` layout; rows under a key that is already there are appended to its rows), and
    ``lines(results)`` its table, read from the whole results once every section has run."""

    name: str
    measure: Callable[[bool], dict[str, Any]]
    lines: Callable[[dict], Sequence[str] | str]


def rows_section(name: str, measure: Callable[[bool], Any], table: Callable[[Any], Any]) -> Section:
    """The usual section: ``measure(quick)`` gives the rows stored under ``name``, ``table(rows)``
    prints them."""
    return Section(name, lambda quick: {name: measure(quick)}, lambda res: table(res[name]))


def or_error(measure: Callable[[bool], Any]) -> Callable[[bool], Any]:
    """``measure``, or ``{"error": "Type: message"}`` where it cannot run here (no GL context,
    no encoder): reported in its table, never fatal."""

    def guarded(quick: bool):
        try:
            return measure(quick)
        except Exception as e:  # noqa: BLE001 - a missing GL context or encoder is reported
            return {"error": f"{type(e).__name__}: {e}"}

    return guarded


def rows_table(title: str, rows: list[dict] | str) -> list[str]:
    """A generic table: the title, one right-aligned column per key of the first row; a string
    instead of rows is the reason there are none (``title: reason``)."""
    if isinstance(rows, str):
        return [f"{title}: {rows}"]
    if not rows:
        return []
    lines = [title, "  " + " ".join(f"{c:>12}" for c in rows[0])]
    for r in rows:
        cells = (f"{v:>12.2f}" if isinstance(v, float) else f"{v!s:>12}" for v in r.values())
        lines.append("  " + " ".join(cells))
    return lines


def text_of(lines: Sequence[str] | str) -> str:
    """A section's table as text, without blank lines at either end."""
    text = lines if isinstance(lines, str) else "\n".join(lines)
    return text.strip("\n")
