"""Where a design's complex comes from: the ``--complex NAME|FILE.json`` contract of the command
line, shared by the viewer, the exhibition and the benchmarks.

- ``generators``: the table of named generators (:data:`GENERATORS`: name, kind, the options it
  reads, builder, one-line doc), which everything that lists generators reads, and
  :class:`Source`, a generator name with its options, or a file path;
- ``load``: a source's complex (``load``; the sphere's: ``load_sphere``, ``sphere_source``;
  either: ``load_any``), its sizes checked against the limits first.

It sits above ``freeform.shapes`` (regions, points files, centrepieces) and the engine, and
below everything that draws.
"""

from freeform.sources.generators import GENERATORS, Generator, Source
from freeform.sources.load import (
    is_sphere,
    load,
    load_any,
    load_globe,
    load_sphere,
    sphere_source,
)

__all__ = [
    "GENERATORS",
    "Generator",
    "Source",
    "is_sphere",
    "load",
    "load_any",
    "load_globe",
    "load_sphere",
    "sphere_source",
]
