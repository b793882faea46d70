"""An SVG's size before it is parsed: its elements and coordinates, every ``<use>`` copy counted.

svgelements expands each ``<use>`` into a copy of what it refers to, and turns every path
command into Python objects, before anything can be counted: a 2.4 KB file of nested
``<use>`` references asks for 10⁹ copies. So the file's XML is read first by the same
standard-library parser (expat, which refuses entity bombs and never fetches external
entities), element by element, keeping only what the count needs: each element's children,
the id its ``<use>`` refers to, and how many numbers its ``d`` or ``points`` hold. The expanded
size of every element is then one pass over that tree (memoised, so a file of 2·10⁴ elements is
2·10⁴ steps however deep its references go), refused against the limits (engine/limits.py)
before svgelements sees the file. A ``<use>`` that refers to itself, directly or through others,
is named.
"""

from __future__ import annotations

import itertools
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

from freeform.engine.errors import cut
from freeform.engine.limits import limit, over
from freeform.shapes.errors import RegionError

#: a number of SVG path or points syntax (what svgelements reads as one coordinate)
_NUMBER = re.compile(rb"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_HREFS = ("href", "{http://www.w3.org/1999/xlink}href")
#: the fewest outline points of a basic shape once flattened (svgread: a curve is at least
#: four points)
_SHAPE_POINTS = {"circle": 16, "ellipse": 16, "rect": 4, "line": 2}
#: bytes fed to the parser at a time (the count is checked between feeds)
_CHUNK = 1 << 16


@dataclass
class _Node:
    children: list[int] = field(default_factory=list)
    ref: str | None = None  # the id a <use> refers to
    points: int = 0  # coordinate pairs in its d or points attribute


def check_svg_size(raw: bytes, name: str) -> None:
    """Refuse an SVG whose elements or outline points, ``<use>`` copies counted, are over the
    limits, whose ``<use>`` refers to itself, or that is not an SVG at all (its first element
    is not ``<svg>``). The file's content is never echoed."""
    nodes, ids = _read_tree(raw, name)
    elements, points = _expanded(nodes, ids, name)
    if elements > limit("svg_elements"):
        raise over("svg_elements", f"{name}: elements")
    if points > limit("outline_points"):
        raise over("outline_points", f"{name}: outline points")


def _read_tree(raw: bytes, name: str) -> tuple[list[_Node], dict[str, int]]:
    """The element tree, as nodes in document order (node 0 the root), and the ids."""
    parser = ET.XMLPullParser(events=("start", "end"))
    nodes: list[_Node] = []
    ids: dict[str, int] = {}
    stack: list[int] = []
    # a piece twice as long after one that ended no tag: expat parses a token cut by a
    # piece's end again from its start when the next piece comes, so one long ``d``
    # attribute fed in fixed pieces would cost its length squared
    at, size = 0, _CHUNK
    try:
        while at < max(len(raw), 1):
            parser.feed(raw[at : at + size])
            at += size
            size *= 2
            for event, elem in parser.read_events():
                size = _CHUNK
                if event == "end":
                    stack.pop()
                    elem.clear()  # only the counts are kept
                    continue
                if not nodes and _local(elem.tag) != "svg":
                    raise RegionError(f"{name}: not an SVG (its first element is not <svg>)")
                if stack:
                    nodes[stack[-1]].children.append(len(nodes))
                stack.append(len(nodes))
                nodes.append(_node(elem))
                if "id" in elem.attrib:
                    ids.setdefault(elem.attrib["id"], len(nodes) - 1)
            if len(nodes) > limit("svg_elements"):
                raise over("svg_elements", f"{name}: elements")
        parser.close()
    except ET.ParseError as e:
        raise RegionError(f"{name}: not a readable SVG ({cut(str(e), 60)})") from None
    if not nodes:
        raise RegionError(f"{name}: not an SVG (no elements)")
    return nodes, ids


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""


def _node(elem: ET.Element) -> _Node:
    a = elem.attrib
    ref = next((a[h] for h in _HREFS if h in a), None)
    ref = ref[1:] if _local(elem.tag) == "use" and ref and ref.startswith("#") else None
    text = a.get("d") or a.get("points") or ""
    # a pair of numbers is a point; an arc's seven numbers are one command, flattened later
    # under the same limit (svgread); a basic shape has at least its corners, or four arcs
    # of four points each
    # (counted up to just over the limit: the totals saturate there anyway)
    numbers = _NUMBER.finditer(text.encode("utf-8", "replace")) if text else ()
    points = sum(1 for _ in itertools.islice(numbers, 2 * int(limit("outline_points")) + 2)) // 2
    points += _SHAPE_POINTS.get(_local(elem.tag), 0)
    return _Node(ref=ref, points=points)


def _expanded(nodes: list[_Node], ids: dict[str, int], name: str) -> tuple[int, int]:
    """(elements, points) of the root with every ``<use>`` expanded; each total saturates just
    over its limit, so a bomb is counted in as many steps as it has elements."""
    cap_e = int(limit("svg_elements")) + 1
    cap_p = int(limit("outline_points")) + 1
    size: list[tuple[int, int] | None] = [None] * len(nodes)
    state = [0] * len(nodes)  # 0 not seen, 1 on the walk, 2 done
    walk = [0]
    while walk:
        k = walk[-1]
        node = nodes[k]
        below = [*node.children, *([ids[node.ref]] if node.ref in ids else [])]
        if state[k] == 0:
            state[k] = 1
            for c in below:
                if state[c] == 1:
                    raise RegionError(
                        f"{name}: a <use> refers to an element that holds it "
                        f"({cut(node.ref or '?', 40)!r}): it would repeat forever"
                    )
                if state[c] == 0:
                    walk.append(c)
            continue
        walk.pop()
        if state[k] == 2:
            continue
        e, p = 1, node.points
        for c in below:
            ce, cp = size[c]
            e, p = min(e + ce, cap_e), min(p + cp, cap_p)
        size[k] = (e, p)
        state[k] = 2
    return size[0]
