"""Every design offers the same members (DesignProtocol), and says what it is by capabilities."""

import inspect

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.complex.sphere import icosphere
from freeform.engine.complex.torus import torus_hex
from freeform.engine.design.planar import Design, build_design
from freeform.engine.design.protocol import GEOMETRY_KINDS, DesignProtocol
from freeform.engine.design.sphere import SphereDesign, sphere_design
from freeform.engine.model import Model
from freeform.engine.params import Params

#: every member the protocol declares (attributes, properties and methods)
MEMBERS = sorted(
    set(DesignProtocol.__annotations__)
    | {n for n, v in vars(DesignProtocol).items() if not n.startswith("_") and callable(v)}
    | {n for n, v in vars(DesignProtocol).items() if isinstance(v, property)}
)


@pytest.fixture(scope="module")
def designs():
    return {
        "plane": build_design(delaunay(120, seed=1)),
        "torus": build_design(torus_hex((6, 6))),
        "disk": Model(delaunay(120, seed=1), Params(geometry="disk")).design,
        "sphere": sphere_design(icosphere(1)),
    }


def test_the_protocol_names_the_members_it_promises():
    # a guard on MEMBERS itself: a protocol that lost its members would satisfy anything
    for name in ("params", "structure", "geometry", "rosettes", "segments", "strands"):
        assert name in MEMBERS
    for name in ("crossings", "faces", "periodic", "is_globe", "geometry_kind", "kept"):
        assert name in MEMBERS


@pytest.mark.parametrize("kind", ["plane", "torus", "disk", "sphere"])
def test_every_design_satisfies_the_protocol(designs, kind):
    d = designs[kind]
    assert isinstance(d, DesignProtocol)
    missing = [m for m in MEMBERS if not hasattr(d, m)]
    assert not missing, missing


@pytest.mark.parametrize("cls", [Design, SphereDesign])
def test_both_classes_define_every_member(cls):
    # the class itself, not only an instance: dataclass fields, properties, methods
    fields = set(getattr(cls, "__dataclass_fields__", {}))
    missing = [m for m in MEMBERS if m not in fields and not hasattr(cls, m)]
    assert not missing, missing
    for name in ("rosettes", "polygons", "strands", "crossings", "faces", "strand_points"):
        assert inspect.isfunction(getattr(cls, name)), name


def test_something_else_is_not_a_design():
    assert not isinstance(object(), DesignProtocol)
    assert not isinstance(Params(), DesignProtocol)


@pytest.mark.parametrize(
    "kind, globe, periodic, geometry",
    [
        ("plane", False, False, "plane"),
        ("torus", False, True, "plane"),
        ("disk", False, False, "disk"),
        ("sphere", True, False, "sphere"),
    ],
)
def test_the_capabilities_say_what_a_design_is(designs, kind, globe, periodic, geometry):
    d = designs[kind]
    assert d.is_globe is globe and d.structure.is_globe is globe
    assert d.periodic is periodic and d.structure.periodic is periodic
    assert d.geometry_kind == geometry and geometry in GEOMETRY_KINDS
    # and they describe the data: unit vectors on a globe, complex numbers elsewhere
    p = d.strand_points()
    seg = d.segments
    if globe:
        assert p.shape[1:] == (3,) and np.abs(np.linalg.norm(p, axis=1) - 1).max() < 1e-9
        assert seg.shape[1:] == (2, 3)
    else:
        assert p.dtype.kind == "c" and seg.shape[1:] == (4,)
