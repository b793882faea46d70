"""Gadgets (paper §5): markings and their errors, rosette orders, the re-tiled holes,
the perfect X of thin bowtie barrels, and the usual invariants on gadget designs."""

import functools
import json

import numpy as np
import pytest
from test_motifs import test_no_motif_segment_leaves_its_polygon as check_inside
from test_motifs import test_strands_run_straight_through_every_shared_edge_midpoint as check_mids
from test_strands import check_faces, check_strands

from freeform.cli.main import main
from freeform.engine.complex.generators import bowtie_star, grid_gadgets, hex_lattice
from freeform.engine.complex.triangulation import Gadgets, make_complex
from freeform.engine.design.planar import build_design, build_structure, evaluate
from freeform.engine.errors import ComplexError, DesignFileError, ParameterError
from freeform.engine.io.encode import design_to_dict, parse
from freeform.engine.model import Model
from freeform.engine.params import Params
from freeform.engine.pattern.motifs import (
    build_motifs,
    linear_cache,
    linear_values,
    x_crossings,
    x_overlap,
)
from freeform.engine.pattern.motifs import evaluate as evaluate_motifs
from freeform.engine.pattern.patch import CYCLIC, HEXAGON, PENTAGON
from freeform.engine.tolerances import UPDATE_TOL

from helpers import REPO, polygon_area, seg_cross, wheel
from reference import MATCH_TOL, match_segments, pic_overlaps, reference_segments

# small grids the tests build once (the machine is shared: keep them few and small)
GRIDS = {
    "mixed": lambda: grid_gadgets((8, 7), seed=11),
    "squares": lambda: grid_gadgets((6, 6), seed=2, probs=(0, 1, 0)),
    "bowties": lambda: grid_gadgets((7, 6), seed=5, probs=(0, 0, 1)),
}


@functools.cache
def grid(name):
    return GRIDS[name]()


@functools.cache
def design(name, tau=0.8, theta_deg=72.0):
    return build_design(grid(name), Params(tau=tau, theta_deg=theta_deg))


# ----------------------------------------------------------------------------- markings


def bowtie_cells():
    """A 3x3 grid of bowtie cells: its complex and its bowtie edges."""
    cx = grid_gadgets((3, 3), seed=1, probs=(0, 0, 1))
    return cx, cx.gadgets.bowtie.tolist()


def remark(cx, square=(), bowtie=()):
    g = Gadgets(square=np.asarray(square, np.int64), bowtie=np.asarray(bowtie, np.int64))
    return make_complex(cx.faces, cx.vertices, gadgets=g, source="marked.json")


def test_bad_square_markings_name_the_gadget_and_vertex():
    w = wheel(4)  # centre 0 of degree 4 on a ring of four boundary vertices
    remark(w, square=[0])  # the one valid square
    cases = [
        (w, [1], "square gadget at vertex 1: vertex 1 is on the boundary"),
        (w, [7], "square gadget at vertex 7: vertex 7 does not exist"),
        (w, [0, 0], "square gadget at vertex 0 is listed twice"),
    ]
    hx = hex_lattice((4, 4))
    inner = int(np.flatnonzero(hx.topology.interior)[0])
    cases.append((hx, [inner], f"square gadget at vertex {inner}: vertex {inner} has degree 6"))
    for cx, sq, message in cases:
        with pytest.raises(ComplexError) as err:
            remark(cx, square=sq)
        assert str(err.value).startswith("marked.json: ") and message in str(err.value)


def test_bad_bowtie_markings_name_the_gadget_and_vertex():
    cx, bowties = bowtie_cells()
    a, b = bowties[4]  # the middle cell
    remark(cx, bowtie=bowties)
    corner = int(np.flatnonzero(~cx.topology.boundary & (cx.topology.degree != 4))[0])
    nb = int(cx.topology.neighbours(corner)[0])
    other = bowties[0][0]
    cases = [
        ([[a, a]], f"bowtie gadget ({a}, {a}): the edge joins vertex {a} to itself"),
        ([[a, other]], f"bowtie gadget ({a}, {other}): vertices {a} and {other} are not adjacent"),
        ([[corner, nb]], f"vertex {corner} has degree"),
        ([[a, b], [b, a]], f"bowtie gadget ({b}, {a}) overlaps bowtie gadget ({a}, {b})"),
    ]
    for bt, message in cases:
        with pytest.raises(ComplexError) as err:
            remark(cx, bowtie=bt)
        assert message in str(err.value), str(err.value)
    with pytest.raises(ComplexError, match=rf"\({a}, {b}\) overlaps square gadget at vertex {a}"):
        remark(cx, square=[a], bowtie=[[a, b]])


def test_a_gadget_index_that_is_not_an_integer_is_named_as_written():
    w = wheel(4)
    for g, message in (
        ({"square": [1.5]}, "gadgets: square names 1.5, which is not a vertex index"),
        ({"bowtie": [[0, np.nan]]}, "gadgets: bowtie names nan, which is not a vertex index"),
    ):
        with pytest.raises(ComplexError) as err:
            make_complex(w.faces, w.vertices, gadgets=g, source="marked.json")
        assert str(err.value) == f"marked.json: {message}"


def test_gadgets_on_a_torus_are_refused():
    from freeform.engine.complex.torus import torus_hex

    t = torus_hex((4, 4))
    with pytest.raises(ComplexError, match="torus"):
        make_complex(t.faces, torus=True, gadgets=Gadgets(square=np.array([0])))


def test_gadget_markings_in_a_complex_file(tmp_path, capsys):
    cx = grid("bowties")
    data = {"complex": {"faces": cx.faces.tolist(), "gadgets": {"bowtie": [[1.5, 2]]}}}
    message = r"^g\.json: complex\.gadgets names 1\.5, not a vertex index$"
    with pytest.raises(DesignFileError, match=message):
        parse(data, "g.json")
    src = tmp_path / "g.json"
    a, b = cx.gadgets.bowtie[0].tolist()
    bad = {"complex": {"faces": cx.faces.tolist(), "gadgets": {"square": [a], "bowtie": [[a, b]]}}}
    src.write_text(json.dumps(bad))
    assert main(["export", "--complex", str(src), "-o", str(tmp_path / "o.json")]) == 2
    err = capsys.readouterr().err
    assert str(src) in err and f"vertex {a}" in err and err.count("\n") == 1


def test_gadgets_round_trip_through_the_design_file():
    d = design("mixed")
    out = design_to_dict(d, with_geometry=True)
    cx, _ = parse(out, "round.json")
    assert np.array_equal(cx.gadgets.square, grid("mixed").gadgets.square)
    assert np.array_equal(cx.gadgets.bowtie, grid("mixed").gadgets.bowtie)
    again = build_design(cx)
    assert np.abs(again.segments - d.segments).max() < 1e-12
    assert set(out["polygons"]["kind"]) == {"cyclic", "pentagon", "hexagon"}


# ----------------------------------------------------------------------------- orders


def expected_order(cx, v):
    """paper §5, counted from the flower: a run of r removed neighbours takes r tangencies
    and r + 1 arc midpoints and gives back r arc points, so n = 2·deg - Σ (r + 1)."""
    removed = cx.layout.removed
    nb = cx.topology.neighbours(v)
    gone = removed[nb]
    runs = int((gone & ~np.roll(gone, 1)).sum()) if not gone.all() else 1
    return 2 * len(nb) - int(gone.sum()) - runs


def role_order(cx, v):
    """The same order from the gadgets' roles: -2 per square ring and bowtie c or e, -3 per
    bowtie d or f."""
    lay = cx.layout
    sq = int((lay.square_ring == v).sum())
    ce = int((lay.bowtie_roles[:, [2, 4]] == v).sum())
    df = int((lay.bowtie_roles[:, [3, 5]] == v).sum())
    return 2 * int(cx.topology.degree[v]) - 2 * sq - 2 * ce - 3 * df


@pytest.mark.parametrize("name", sorted(GRIDS))
def test_rosette_orders_follow_the_removed_tangencies(name):
    d = design(name)
    cx = d.structure.complex
    xy = cx.vertices
    corner = np.all(np.abs(xy - np.round(xy)) < 1e-9, axis=1)  # grid corners; the rest are gadgets
    lay = cx.layout
    for r in d.rosettes():
        v = r["vertex"]
        assert r["order"] == expected_order(cx, v) == role_order(cx, v), v
        # and on the grid: 8, plus 2 per diagonal through the corner, plus 1 per bowtie whose
        # d or f it is (paper §5 worked out for grid-gadgets)
        nb = cx.topology.neighbours(v)
        diag = int((corner[nb] & (np.abs(np.abs(xy[nb] - xy[v]) - 1) < 1e-9).all(axis=1)).sum())
        df = int((lay.bowtie_roles[:, [3, 5]] == v).sum())
        assert r["order"] == 8 + 2 * diag + df
    orders = [r["order"] for r in d.rosettes()]
    if name != "squares":
        assert any(n % 2 for n in orders)  # odd orders from the bowties
    else:
        assert set(orders) == {8}  # every cell a square gadget: the classic octagons


@pytest.mark.parametrize("k,gaps,order", [(1, 2, 7), (3, 0, 9), (5, 0, 15), (3, 1, 15)])
def test_bowties_hung_from_a_vertex_give_an_odd_order_centrepiece(k, gaps, order):
    cx = bowtie_star(k, gaps, rings=2)
    assert (cx.layout.bowtie_roles[:, 3] == 0).all()  # the centre is every bowtie's d
    d = build_design(cx, Params(layers=2))
    (centre,) = [r for r in d.rosettes() if r["vertex"] == 0]
    assert centre["order"] == order == expected_order(cx, 0)
    with pytest.raises(ParameterError):
        bowtie_star(1, 0)


def test_the_example_file_has_a_nine_fold_centrepiece():

    from freeform.engine.io.encode import read_file

    cx, params = read_file(REPO / "examples" / "odd-centrepiece.json")
    d = build_design(cx, Params(layers=params["layers"]))
    assert [r["order"] for r in d.rosettes() if r["vertex"] == 0] == [9]


# ----------------------------------------------------------------------------- the patch


@pytest.mark.parametrize("tau", [0.7, 0.9])
@pytest.mark.parametrize("name", ["mixed", "bowties"])
def test_every_gadget_hole_is_tiled_exactly(name, tau):
    """The whole patch is a tiling (positive areas, twins reversed and coincident, areas add up
    to the outline's), and each gadget's fillers tile a disk: their unshared edges form one
    closed cycle whose area is the sum of theirs."""
    p = design(name).structure.patch
    cx = grid(name)
    pts = p.points(tau)
    area = np.array(
        [polygon_area(pts[p.poly_ptr[g] : p.poly_ptr[g + 1]]) for g in range(p.n_polygons)]
    )
    assert (area > 0).all()
    e = np.flatnonzero(p.twin >= 0)
    t = p.twin[e]
    assert (p.twin[t] == e).all()
    assert np.abs(pts[e] - pts[p.nxt[t]]).max() < 1e-12
    assert np.abs(pts[p.nxt[e]] - pts[t]).max() < 1e-12
    out = np.flatnonzero(p.twin < 0)
    a, b = pts[out], pts[p.nxt[out]]
    assert abs(area.sum() - 0.5 * (a.conjugate() * b).imag.sum()) < 1e-9 * area.sum()
    S, B = len(cx.gadgets.square), len(cx.gadgets.bowtie)
    for g in range(S + B):
        polys = np.flatnonzero(p.gadget == g)
        kinds = sorted(p.kind[polys].tolist())
        assert kinds == ([PENTAGON] * 4 if g < S else [PENTAGON] * 4 + [HEXAGON])
        edges = np.concatenate([np.arange(p.poly_ptr[q], p.poly_ptr[q + 1]) for q in polys])
        tw = p.twin[edges]
        rim = edges[(tw < 0) | ~np.isin(p.poly_of[np.maximum(tw, 0)], polys)]
        starts, ends = p.key[rim], p.key[p.nxt[rim]]
        assert sorted(starts.tolist()) == sorted(ends.tolist())  # a closed cycle
        za, zb = pts[rim], pts[p.nxt[rim]]
        assert abs(0.5 * (za.conjugate() * zb).imag.sum() - area[polys].sum()) < 1e-12 * 100


def test_a_cyclic_polygon_keeps_its_remaining_tangencies_and_splits_the_arcs():
    d = design("bowties")
    cx, p, pk = grid("bowties"), d.structure.patch, d.structure.packing
    pts = p.points(0.8)
    removed = cx.layout.removed
    for g in np.flatnonzero(p.kind == CYCLIC):
        v = p.vertex[g]
        q = pts[p.poly_ptr[g] : p.poly_ptr[g + 1]]
        assert len(q) == expected_order(cx, v)
        assert np.abs(np.abs(q - pk.z[v]) / (0.8 * pk.radii[v]) - 1).max() < 1e-12
        # the tangency directions of the kept neighbours are among its vertices
        nb = cx.topology.neighbours(v)
        kept = nb[~removed[nb]]
        u = (pk.z[kept] - pk.z[v]) / np.abs(pk.z[kept] - pk.z[v])
        dirs = (q - pk.z[v]) / np.abs(q - pk.z[v])
        assert np.abs(u[:, None] - dirs[None, :]).min(axis=1).max() < 1e-12
        # between two kept tangencies the arc is cut into equal pieces
        ang = np.diff(np.unwrap(np.angle(np.append(dirs, dirs[0]))))
        assert (ang > 0).all()
        at = np.sort(np.abs(u[:, None] - dirs[None, :]).argmin(axis=1))  # the tangencies
        for i, j in zip(at, np.append(at[1:], at[0] + len(q)), strict=True):
            pieces = ang[np.arange(i, j) % len(q)]
            assert np.ptp(pieces) < 1e-12, (v, pieces)


# ----------------------------------------------------------------------------- motifs


@pytest.mark.parametrize("tau,theta", [(0.8, 72.0), (0.7, 65.0), (0.9, 72.0)])
@pytest.mark.parametrize("name", sorted(GRIDS))
def test_gadget_designs_keep_the_motif_and_strand_invariants(name, tau, theta):
    """Segments inside their polygons, strands straight through every edge midpoint and every
    crossing, alternation, no unlisted crossings, faces 2-coloured with one petal per order."""
    d = design(name, tau, theta)
    check_inside(d)
    check_mids(d)
    check_strands(d)
    check_faces(d)


@pytest.mark.parametrize("tau,theta", [(0.8, 72.0), (0.7, 65.0), (0.9, 72.0)])
@pytest.mark.parametrize("name", ["mixed", "bowties"])
def test_gadget_motifs_match_the_reference(name, tau, theta):
    d = design(name, tau, theta)
    cx, pk = grid(name), d.structure.packing
    g = cx.gadgets
    ref = reference_segments(
        cx.faces,
        pk.z,
        pk.radii,
        cx.topology.interior,
        d.kept,
        tau,
        np.radians(theta),
        (g.square.tolist(), g.bowtie.tolist()),
    )
    assert match_segments(d.segments, ref) < MATCH_TOL


def test_fast_update_equals_rebuild_on_gadget_designs():
    """The fast update keeps the structure's X/PIC choices and says when they are stale; the
    pipeline remakes them. Both are checked against the independent reference, which makes
    the choices afresh for every (τ, θ)."""
    cx = grid("mixed")
    s = build_structure(cx)
    pk, g = s.packing, cx.gadgets
    for tau, theta in [(0.8, 72.0), (0.79, 71.0), (0.7, 65.0), (0.9, 72.0)]:
        p = Params(tau=tau, theta_deg=theta)
        fast, full = evaluate(s, p), build_design(cx, p)
        ref = reference_segments(
            cx.faces,
            pk.z,
            pk.radii,
            cx.topology.interior,
            s.kept,
            tau,
            np.radians(theta),
            (g.square.tolist(), g.bowtie.tolist()),
        )
        near = np.searchsorted(np.flatnonzero(s.patch.kind == HEXAGON), s.motifs.x.near_poly)
        same_choice = fast.geometry.x_mismatch == 0
        assert same_choice == np.array_equal(full.structure.x_mask[near], s.x_mask[near])
        if same_choice:  # the structure's X/PIC choices are the ones τ, θ call for
            assert match_segments(fast.segments, ref) < MATCH_TOL
            assert np.abs(fast.geometry.points - full.geometry.points).max() <= UPDATE_TOL * 10
        # the pipeline remakes the choices when τ, θ call for it
        pipe = Model(cx)
        got = pipe.set(tau=tau, theta_deg=theta)
        assert got.geometry.x_mismatch == 0
        assert match_segments(got.segments, ref) < MATCH_TOL
        assert got.structure.packing is pipe.design.structure.packing


def test_per_circle_tau_reaches_the_gadget_o_points():
    s = design("mixed").structure
    p, mt = s.patch, s.motifs
    nv = s.complex.n_vertices
    g1 = evaluate_motifs(mt, 0.8, np.radians(72), s.cache)
    g2 = evaluate_motifs(mt, np.full(nv, 0.8), np.radians(72))
    assert np.abs(g1.points - g2.points).max() < 1e-12
    rng = np.random.default_rng(4)
    tau = rng.uniform(0.7, 0.9, nv)
    z = p.points(tau)
    # an o point is the mean of the arc points it is made of (found by their τ terms)
    inst, circle, spoke = p.tau_terms()
    o = np.flatnonzero((p.owner < 0) & np.isin(np.arange(len(z)), p.extra_inst))
    for i in o[:50]:
        terms = inst == i
        pts = p.anchor[i] + (tau[circle[terms]] * spoke[terms]).sum()
        assert abs(pts - z[i]) < 1e-12
    # ∂z/∂τ_v is the sum of the terms: a finite difference agrees
    v = int(circle[np.isin(inst, o)][0])
    dt = np.zeros(nv)
    dt[v] = 1e-6
    fd = (p.points(tau + dt) - z) / 1e-6
    exact = np.bincount(inst[circle == v], spoke[circle == v].real, len(z)) + 1j * np.bincount(
        inst[circle == v], spoke[circle == v].imag, len(z)
    )
    assert np.abs(fd - exact).max() < 1e-6
    # and the motifs' linear rows use them: rows over per-circle τ equal rows over the points
    direct = mt.lin @ z[mt.lin_inst]
    assert np.abs(linear_values(mt, tau) - direct).max() < 1e-12


# ----------------------------------------------------------------------------- the perfect X


def barrel(w, s=0.45, h=1.0):
    """A centrally symmetric barrel o, j, j', o', ℓ', ℓ: o, o' at ±w on the axis, the flat
    sides (on D below, F above) from -s to s at heights ∓h. Small w: thin."""
    return np.array([-w, -s - 1j * h, s - 1j * h, w, s + 1j * h, -s + 1j * h])


def plain_pic_crosses(q, theta):
    """Whether the V's of plain PIC at o and o' cross: an independent check of the rule."""
    n = 6
    m = (q + np.roll(q, -1)) / 2
    t = np.roll(q, -1) - q

    def apex(i):
        j = (i + 1) % n
        da, db = t[i] * np.exp(1j * theta), -t[j] * np.exp(-1j * theta)
        s = ((m[j] - m[i]).conjugate() * db).imag / (da.conjugate() * db).imag
        return m[i] + s * da

    po, pp = apex(5), apex(2)
    va = [(m[5], po), (po, m[0])]
    vb = [(m[2], pp), (pp, m[3])]
    return any(seg_cross(a, b, c, d) for a, b in va for c, d in vb)


def test_the_x_rule_triggers_on_a_thin_barrel_and_not_on_a_fat_one():
    th = np.radians(72)
    thin, fat = barrel(0.55), barrel(1.6, 0.8, 0.7)
    assert plain_pic_crosses(thin, th) and not plain_pic_crosses(fat, th)
    assert x_overlap(np.stack([thin, fat]), th).tolist() == [True, False]
    assert pic_overlaps(thin, th) and not pic_overlaps(fat, th)  # the reference agrees


def test_the_perfect_x_is_where_pic_leaves_off():
    """Narrowing a barrel, PIC's two V's meet at one point, and that point is the crossing of
    the X through m0, m3 and m5, m2: the X continues PIC (it is no jump in the drawing)."""
    th = np.radians(72)
    lo, hi = 0.3, 2.0  # x_overlap(lo) is True, x_overlap(hi) False
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if x_overlap(barrel(mid)[None], th)[0] else (lo, mid)
    q = barrel(hi)
    m = (q + np.roll(q, -1)) / 2
    t = np.roll(q, -1) - q
    da, db = t[5] * np.exp(1j * th), -t[0] * np.exp(-1j * th)
    po = m[5] + ((m[0] - m[5]).conjugate() * db).imag / (da.conjugate() * db).imag * da
    assert abs(po) < 1e-9  # the V at o reaches the middle, where the one at o' does
    # the X's crossing, as the engine computes it, is that point
    c, proper = x_crossings(m[[0, 3, 5, 2]][None])
    assert proper[0] and abs(c[0] - po) < 1e-9


def test_the_x_removes_the_overlap_in_a_design():
    cx = grid("bowties")
    d = design("bowties", 0.7, 72.0)
    s = d.structure
    xc = s.motifs.x
    assert xc.drawn_x.sum() >= 10  # thin at τ = 0.7: the X almost everywhere
    seg = d.segments
    a, b = seg[:, 0] + 1j * seg[:, 1], seg[:, 2] + 1j * seg[:, 3]
    crossings = set(np.round(d.geometry.points[s.strands.cross_id], 9).tolist())
    for g, is_x in zip(xc.drawn_poly, xc.drawn_x, strict=True):
        k = np.flatnonzero(s.motifs.seg_poly == g)
        for i in k:  # the motif no longer overlaps itself
            assert not seg_cross(a[i], b[i], a[k], b[k], eps=1e-14).any()
        if is_x:  # the X's crossing is a listed crossing of two strands
            e = np.flatnonzero(s.motifs.fill_poly == g)[5]
            c = d.geometry.points[s.motifs.off_fp + e]
            assert np.round(c, 9) in crossings
    # without the fix PIC falls back in those barrels (their V's ran into each other)
    mt = build_motifs(s.patch, s.kept, np.zeros_like(s.x_mask))
    geo = evaluate_motifs(mt, 0.7, np.radians(72), linear_cache(mt))
    broken = np.unique(mt.fill_poly[~geo.apex_ok])
    assert set(xc.drawn_poly[xc.drawn_x].tolist()) <= set(broken.tolist())
    assert d.geometry.broken_fillers == 0 and cx.layout is not None


def test_the_x_does_not_trigger_on_fat_barrels():
    d = design("bowties", 0.9, 60.0)
    assert not d.structure.x_mask.any()
    assert d.geometry.broken_fillers == 0
    assert len(d.structure.motifs.x.drawn_poly) > 0


def test_stale_x_choices_are_reported():
    """evaluate keeps the structure's choices (its strands stay valid); x_mismatch says how
    many barrels the new τ, θ would draw the other way."""
    s = build_structure(grid("bowties"), tau=0.9, theta=np.radians(60))
    d = evaluate(s, Params(tau=0.7, theta_deg=72))
    assert d.geometry.x_mismatch > 0
    check_strands(d)


# ----------------------------------------------------------------------------- command line


def test_grid_gadgets_from_the_command_line(tmp_path, capsys):
    out = tmp_path / "g.json"
    args = ["export", "--complex", "grid-gadgets", "--grid", "6x5", "--seed", "4"]
    given = ["--gadget-probs", "0.2,0.3,0.5", "--with-geometry"]
    assert main([*args, *given, "-o", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["complex"]["gadgets"]["bowtie"] and data["complex"]["gadgets"]["square"]
    assert "hexagon" in data["polygons"]["kind"]
    assert main([*args, "--gadget-probs", "1,2", "-o", str(out)]) == 2
    assert "--gadget-probs" in capsys.readouterr().err
    assert main([*args, "--gadget-probs", "0,0,0", "-o", str(out)]) == 2
    assert "--gadget-probs" in capsys.readouterr().err
    star = tmp_path / "s.json"
    star_args = ["--complex", "bowtie-star", "--bowties", "3", "--with-geometry"]
    assert main(["export", *star_args, "-o", str(star)]) == 0
    ros = json.loads(star.read_text())["rosettes"]
    assert [n for v, n in zip(ros["vertex"], ros["order"], strict=True) if v == 0] == [9]
