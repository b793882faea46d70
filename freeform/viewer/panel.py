"""The control panel, the help overlay and the progress indicator (imgui; immediate mode).

Every function here takes the :class:`~freeform.viewer.state.AppState` and nothing else that
lives: it reads and edits the state's fields and queues :class:`Action` s for the application.
Sliders and menus for parameters are generated from the field metadata of the frozen records
(``Params``, ``Look``, ``Motion``: label, help, lo, hi, unit, choices), so a parameter added to
one of those records appears in the panel without touching this file.
"""

from __future__ import annotations

from dataclasses import fields, replace

from imgui_bundle import imgui

from freeform.engine.animation import Motion
from freeform.engine.params import Params
from freeform.render.scene.records import rgba
from freeform.render.style.look import look_after_geometry_change
from freeform.render.style.palettes import PALETTES, palette
from freeform.sources.generators import GENERATORS, is_sphere_generator
from freeform.viewer.keys import MOUSE_HELP, SHORTCUTS
from freeform.viewer.state import AppState

PANEL_WIDTH = 340.0
#: parameters whose change needs a rebuild (everything else in Params is per frame)
REBUILD_PARAMS = ("layers", "solver", "boundary")
#: where the generator options' widgets stop (they are not in metadata: Source is plain data)
POINTS_RANGE = (20, 20000)
GRID_RANGE = (2, 200)
#: icosphere subdivisions offered (10·4^K + 2 vertices: 7 is the points limit's last)
SUBDIVISIONS_RANGE = (0, 7)
#: ranges of Look fields shown on a log scale (they span three decades)
_LOG_FIELDS = {"line_width", "band_width"}
_ERROR = (1.0, 0.45, 0.4, 1.0)


def _label(f) -> str:
    return f.metadata.get("label") or f.name.replace("_", " ")


def _help(f) -> None:
    text = f.metadata.get("help")
    if text:
        imgui.set_item_tooltip(text)


def _fmt(value_kind: str, unit: str) -> str:
    unit = unit.replace("%", "%%")
    return ("%d" if value_kind == "int" else "%.3f") + unit


def edit_record(record, names=None, *, skip=(), rects=None, key=""):
    """Widgets for the fields of a frozen dataclass ``record``, from its field metadata.

    Floats and ints with ``lo``/``hi`` get sliders (an open range stays strictly inside),
    fields with ``choices`` a menu, bools a checkbox; other fields are left to the caller.
    With ``rects``, each widget's frame rectangle (x0, y0, x1, y1) in screen points is stored
    under ``key + name`` (tests drive the panel with it). Returns ``(new record, changed names,
    committed names)``: *changed* while a slider moves,
    *committed* when an edit is finished (slider released, menu picked), for changes that are
    costly to apply.
    """
    changed, committed = [], []
    values = {}
    for f in fields(record):
        if (names is not None and f.name not in names) or f.name in skip:
            continue
        m, v = f.metadata, getattr(record, f.name)
        label = f"{_label(f)}##{key}{f.name}"
        new, edited, done = v, False, False
        if isinstance(v, bool):  # before choices: a bool may list (False, True) as its choices
            edited, new = imgui.checkbox(label, v)
            done = edited
        elif m.get("choices"):
            choices = list(m["choices"])
            i = choices.index(v) if v in choices else 0
            edited, i = imgui.combo(label, i, [str(c) for c in choices])
            new, done = choices[i], edited
        elif isinstance(v, tuple) and len(v) == 2 and all(isinstance(x, int) for x in v):
            # a pair such as periods (WxH); widgets generated here need a range: 1 to 16
            edited, pair = imgui.slider_int2(label, list(v), 1, 16)
            new = (int(pair[0]), int(pair[1]))
            done = imgui.is_item_deactivated_after_edit()
        elif isinstance(v, int) and m.get("lo") is not None:
            lo, hi = int(m["lo"]), int(m["hi"])
            edited, new = imgui.slider_int(label, v, lo, hi, _fmt("int", m.get("unit", "")))
            done = imgui.is_item_deactivated_after_edit()
        elif isinstance(v, float) and m.get("lo") is not None:
            lo, hi = float(m["lo"]), float(m["hi"])
            if m.get("open_range", False):
                eps = 1e-3 * (hi - lo)
                lo, hi = lo + eps, hi - eps
            flags = imgui.SliderFlags_.logarithmic if f.name in _LOG_FIELDS else 0
            edited, new = imgui.slider_float(
                label, v, lo, hi, _fmt("float", m.get("unit", "")), flags
            )
            new = min(max(float(new), lo), hi)
            done = imgui.is_item_deactivated_after_edit()
        else:
            continue
        _help(f)
        if rects is not None:  # the widget's frame (its label, right of it, excluded)
            a, b = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            rects[key + f.name] = (a.x, a.y, min(a.x + imgui.calc_item_width(), b.x), b.y)
        if edited and new != v:
            values[f.name] = new
            changed.append(f.name)
        if done:
            committed.append(f.name)
    return (replace(record, **values) if values else record), changed, committed


def _record(state: AppState, key: str) -> None:
    """Remember the last widget's rectangle (screen points) under ``key``."""
    a, b = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    state.widget_rects[key] = (a.x, a.y, b.x, b.y)


# ----------------------------------------------------------------------------- sections


def source_section(state: AppState) -> None:
    """Generator and its options, or a file; new seed; load."""
    _generator_menu(state)
    src = state.source
    if not src.is_file and src.complex in GENERATORS:
        if _generator_options(state, GENERATORS[src.complex].options):
            state.ask("rebuild")
    _, state.load_path = imgui.input_text("file##src", state.load_path)
    imgui.set_item_tooltip("a design file (freeform export) or a complex file; or drop one here")
    imgui.same_line()
    if imgui.small_button("load##src") and state.load_path:
        state.ask("load", state.load_path)
    if src.is_file:
        imgui.text_disabled(src.complex)


def _generator_menu(state: AppState) -> None:
    """Every generator of the table (its doc as the tooltip), then "file"."""
    src = state.source
    names = [*GENERATORS, "file"]
    current = "file" if src.is_file else src.complex
    i = names.index(current) if current in names else 0
    edited, i = imgui.combo("complex##src", i, names)
    if current in GENERATORS:
        imgui.set_item_tooltip(GENERATORS[current].doc)
    if edited and names[i] != current:
        if names[i] == "file":
            state.load_path = state.load_path or ""
        else:
            state.source = replace(src, complex=names[i])
            state.ask("rebuild")


def _generator_options(state: AppState, used: tuple[str, ...]) -> bool:
    """Widgets for the options the generator reads; whether an edit was committed (a rebuild)."""
    src, commit = state.source, False
    if "subdivisions" in used:
        _, k = imgui.slider_int("subdivisions##src", src.subdivisions, *SUBDIVISIONS_RANGE)
        imgui.set_item_tooltip("times each icosahedron face is cut into four")
        src = replace(src, subdivisions=int(k))
        commit |= imgui.is_item_deactivated_after_edit()
    if "points" in used:
        _, n = imgui.slider_int(
            "points##src", src.points, *POINTS_RANGE, "%d", imgui.SliderFlags_.logarithmic
        )
        imgui.set_item_tooltip("number of random points (about 0.8 rosette each)")
        src = replace(src, points=int(n))
        commit |= imgui.is_item_deactivated_after_edit()
    if "grid" in used:
        _, g = imgui.input_int2("grid W×H##src", list(src.grid))
        g = (min(max(g[0], GRID_RANGE[0]), GRID_RANGE[1]), min(max(g[1], 2), GRID_RANGE[1]))
        src = replace(src, grid=g)
        commit |= imgui.is_item_deactivated_after_edit()
    if "seed" in used:
        src, committed = _seed_field(state, src)
        commit |= committed
    for opt, choices in (("sampler", ("blue", "uniform")), ("diagonals", ("alternate", "same"))):
        if opt in used:
            cur = getattr(src, opt)
            k = choices.index(cur) if cur in choices else 0
            edited, k = imgui.combo(f"{opt}##src", k, list(choices))
            if edited:
                src = replace(src, **{opt: choices[k]})
                commit = True
    if "symmetry" in used and GENERATORS[src.complex].kind == "torus":
        src, committed = _wallpaper_field(src)
        commit |= committed
    elif "symmetry" in used:
        src, committed = _symmetry_field(src)
        commit |= committed
    state.source = src
    return commit


#: the symmetry menu: none, rotations only, rotations and mirrors (engine/complex/symmetry.py)
SYMMETRY_KINDS = ("none", "c", "d")
SYMMETRY_ORDERS = (2, 24)


def _symmetry_field(src):
    """``--symmetry``: the kind (none, cN, dN) and the order N; a change commits when the
    widget is let go. Returns (source, committed)."""
    text = src.symmetry.lower()
    kind = text[:1] if text[:1] in ("c", "d") else "none"
    n = int(text[1:]) if text[1:].isdigit() else 8
    edited, k = imgui.combo("symmetry##src", SYMMETRY_KINDS.index(kind), list(SYMMETRY_KINDS))
    imgui.set_item_tooltip("exact rosette symmetry: N rotations (c), and N mirrors too (d)")
    committed = edited
    kind = SYMMETRY_KINDS[k]
    if kind != "none":
        _, n = imgui.slider_int("order N##src", n, *SYMMETRY_ORDERS)
        committed |= imgui.is_item_deactivated_after_edit()
    value = "" if kind == "none" else f"{kind}{int(n)}"
    return replace(src, symmetry=value), committed


#: the wallpaper menu for a torus (engine/complex/wallpaper.py's groups, written out so that the
#: panel needs no engine import; a test compares them)
WALLPAPER_KINDS = ("none", "p1", "p2", "p3", "p4", "p6", "p31m", "p3m1", "p4m", "p4g", "p6m")


def _wallpaper_field(src):
    """``--symmetry`` for a torus: none or a wallpaper group; a choice commits at once.
    Returns (source, committed)."""
    cur = src.symmetry.lower() if src.symmetry.lower() in WALLPAPER_KINDS else "none"
    edited, k = imgui.combo("symmetry##src", WALLPAPER_KINDS.index(cur), list(WALLPAPER_KINDS))
    imgui.set_item_tooltip("an exact wallpaper group: rotations of order 2, 3, 4, 6; m: mirrors")
    value = "" if WALLPAPER_KINDS[k] == "none" else WALLPAPER_KINDS[k]
    return replace(src, symmetry=value), edited


def _seed_field(state: AppState, src):
    """The seed: typing commits when the field is left, its − / + buttons at once; "new" asks
    for a random one. Returns (source, committed)."""
    edited, s = imgui.input_int("seed##src", src.seed)
    committed = imgui.is_item_deactivated_after_edit() or (edited and not imgui.is_item_active())
    imgui.same_line()
    if imgui.small_button("new##seed"):
        state.ask("new_seed")
    imgui.set_item_tooltip("a random seed (R)")
    return replace(src, seed=int(s)), committed


def params_section(state: AppState, animated: tuple[str, ...]) -> None:
    """τ, θ (live), layers and solver (rebuild), from ``Params`` metadata."""
    shown = state.live if animated else state.params
    rec = replace(state.params, **{n: getattr(shown, n) for n in animated})
    # a sphere complex is drawn on the sphere whatever the geometry parameter (plane or disk)
    on_sphere = is_sphere_generator(state.source.complex)
    skip = ("geometry",) if on_sphere else ()
    new, changed, committed = edit_record(rec, skip=skip, rects=state.widget_rects, key="p.")
    if on_sphere:
        imgui.text_disabled("geometry: the sphere")
    moving = [n for n in changed if n in animated]
    if moving:  # grabbing an animated slider stops that motion and keeps the value
        anim = state.animation
        for n in moving:
            anim = replace(anim, **{n: replace(getattr(anim, n), enabled=False)})
        state.animation = anim
    old_geometry = state.params.geometry
    state.params = replace(
        state.params, **{f.name: getattr(new, f.name) for f in fields(Params) if f.name in changed}
    )
    if state.params.geometry != old_geometry:  # the disk's local widths follow the geometry
        state.look = look_after_geometry_change(state.look, old_geometry, state.params.geometry)
    if any(n in REBUILD_PARAMS for n in committed):
        state.ask("rebuild")


def look_section(state: AppState) -> None:
    """Style, widths, gap, palette, background, from ``Look`` metadata."""
    # a globe has no local band widths (its strokes are foreshortened instead) and no periods
    globe = ("band_local", "periods", "tile") if is_sphere_generator(state.source.complex) else ()
    look, _, _ = edit_record(
        state.look, skip=("palette", "background", *globe), rects=state.widget_rects, key="l."
    )
    names = sorted(PALETTES)
    i = names.index(look.palette) if look.palette in names else 0
    edited, i = imgui.combo("palette##look", i, names)
    _record(state, "l.palette")
    if edited:
        look = replace(look, palette=names[i], background=None)
    custom = look.background is not None
    edited, custom = imgui.checkbox("own background##look", custom)
    _record(state, "l.background")
    if edited:
        look = replace(look, background=palette(look.palette).background if custom else None)
    if look.background is not None:
        r, g, b, _ = rgba(look.background)
        edited, col = imgui.color_edit3("background##look", [r, g, b])
        if edited:
            look = replace(look, background="#" + "".join(f"{round(c * 255):02x}" for c in col))
    if look != state.look:
        state.look = look


def animation_section(state: AppState) -> None:
    """On/off, pause, and each motion's range, period and waveform (``Motion`` metadata)."""
    _, state.animate = imgui.checkbox("animate (A)", state.animate)
    imgui.same_line()
    _, state.paused = imgui.checkbox("paused (Space)", state.paused)
    pf = {f.name: f for f in fields(Params)}
    anim = state.animation
    for name in ("tau", "theta_deg"):
        m: Motion = getattr(anim, name)
        f = pf[name]
        imgui.separator_text(_label(f))
        m, _, _ = edit_record(
            m, ("enabled", "period_s", "waveform"), rects=state.widget_rects, key=f"a.{name}."
        )
        lo, hi = float(f.metadata["lo"]), float(f.metadata["hi"])
        eps = 1e-3 * (hi - lo)
        _, a, b = imgui.drag_float_range2(
            f"range##a.{name}",
            m.lo,
            m.hi,
            (hi - lo) / 500.0,
            lo + eps,
            hi - eps,
            _fmt("float", f.metadata["unit"]),
        )
        _record(state, f"a.{name}.range")
        m = replace(m, lo=min(max(a, lo + eps), hi - eps), hi=min(max(b, lo + eps), hi - eps))
        anim = replace(anim, **{name: m})
    state.animation = anim


def output_section(state: AppState) -> None:
    """Save PNG at any size, SVG, design file; screenshot."""
    _, state.out_path = imgui.input_text("name##out", state.out_path)
    imgui.set_item_tooltip("file name without extension (a folder may be given)")
    _, wh = imgui.input_int2("PNG W×H##out", list(state.png_size))
    state.png_size = (min(max(wh[0], 1), 65536), min(max(wh[1], 1), 65536))
    stem = state.out_path or "freeform"
    if imgui.button("save PNG##out"):
        state.ask("save_png", (stem + ".png", state.png_size))
    imgui.same_line()
    if imgui.button("save SVG##out"):
        state.ask("save_svg", stem + ".svg")
    imgui.same_line()
    if imgui.button("save design##out"):
        state.ask("save_design", stem + ".json")
    if imgui.button("screenshot (S)##out"):
        state.ask("screenshot", None)
    imgui.same_line()
    if imgui.button("fit (0)##out"):
        state.ask("fit")
    imgui.same_line()
    if imgui.button("help (F1)##out"):
        state.show_help = not state.show_help


def editor_section(state: AppState) -> None:
    """Edit mode (viewer/edit/editor.py): tool, undo / redo, save, and the picked rosette's
    tuning."""
    on = imgui.checkbox("edit mode (E)##ed", state.editing)[0]
    _record(state, "ed.mode")
    if on:
        state.ask("edit")
    if not state.editing:
        imgui.text_disabled("E: edit points, keep, gadgets, tuning")
        return
    _edit_tools(state)
    v = state.edit_selected
    if state.edit_tool != "tune":
        return
    if v < 0:
        imgui.text_disabled("click a rosette to tune it")
        return
    imgui.text(f"rosette {v}")
    entry, done = _tuning(state, dict(state.edit_tuning))
    state.edit_tuning = entry
    if done:
        state.ask("edit_tune", (v, entry))


def _edit_tools(state: AppState) -> None:
    """The tools, the counts, undo / redo and saving the complex."""
    from freeform.viewer.edit.editor import TOOLS

    for i, tool in enumerate(TOOLS):
        if i % 3:  # three to a line: the panel is narrow
            imgui.same_line()
        if imgui.radio_button(f"{tool}##ed", state.edit_tool == tool):
            state.edit_tool = tool
        _record(state, f"ed.tool.{tool}")
    n, back, fwd = state.edit_counts
    imgui.text(f"{n} points; {back} undo, {fwd} redo steps")
    if imgui.button("undo (Ctrl+Z)##ed"):
        state.ask("edit_undo")
    imgui.same_line()
    if imgui.button("redo (Ctrl+Y)##ed"):
        state.ask("edit_redo")
    _, state.edit_path = imgui.input_text("file##ed", state.edit_path)
    if imgui.button("save complex (Ctrl+S)##ed"):
        state.ask("edit_save", state.edit_path)


def _tuning(state: AppState, entry: dict) -> tuple[dict, bool]:
    """A rosette's own τ, α and colour, each switched on or off; returns (the tuning entry,
    whether an edit was finished)."""
    done = False
    for key, label, default in (("tau", "τ", 0.8), ("alpha", "α", 0.5)):
        own, has = imgui.checkbox(f"own {label}##ed{key}", key in entry)
        if own:
            done = True
            if has:
                entry[key] = default
            else:
                entry.pop(key, None)
        if key in entry:
            imgui.same_line()
            _, x = imgui.slider_float(f"##ed{key}v", float(entry[key]), 0.05, 0.99, "%.3f")
            _record(state, f"ed.{key}")
            entry[key] = float(x)
            done |= imgui.is_item_deactivated_after_edit()
    own, has = imgui.checkbox("own colour##edc", "color" in entry)
    if own:
        done = True
        if has:
            entry["color"] = "#b03030"
        else:
            entry.pop("color", None)
    if "color" in entry:
        imgui.same_line()
        r, g, b, _ = rgba(entry["color"])
        _, c = imgui.color_edit3("##edcv", [r, g, b])
        entry["color"] = "#{:02x}{:02x}{:02x}".format(*(round(255 * x) for x in c[:3]))
        done |= imgui.is_item_deactivated_after_edit()
    return entry, done


def stats_section(state: AppState) -> None:
    st = state.stats
    imgui.text(
        f"frame {st.median_ms('frame'):.1f} ms  ({st.fps():.1f} fps)   "
        f"update {st.median_ms('update'):.1f} ms   draw {st.median_ms('draw'):.1f} ms"
    )
    imgui.text(f"{state.rosettes} rosettes, {state.broken} fillers used the fallback")
    if state.design_label:
        imgui.text_disabled(state.design_label)


def control_panel(state: AppState, animated: tuple[str, ...]) -> None:
    """The whole panel, docked at the left edge."""
    vp = imgui.get_main_viewport()
    imgui.set_next_window_pos(vp.work_pos, imgui.Cond_.always)
    imgui.set_next_window_size((PANEL_WIDTH * state.ui_scale, vp.work_size.y), imgui.Cond_.always)
    imgui.set_next_window_bg_alpha(0.85)
    flags = imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize
    imgui.begin("freeform", None, flags)
    imgui.push_item_width(-120.0 * state.ui_scale)
    try:
        if state.exhibition:
            if imgui.collapsing_header("exhibition", imgui.TreeNodeFlags_.default_open):
                for line in state.playlist_lines:
                    imgui.text(line)
                if imgui.button("next design (N)"):
                    state.ask("next_seed")
        elif imgui.collapsing_header("design", imgui.TreeNodeFlags_.default_open):
            source_section(state)
        if not state.exhibition and imgui.collapsing_header(
            "edit", imgui.TreeNodeFlags_.default_open
        ):
            editor_section(state)
        if imgui.collapsing_header("parameters", imgui.TreeNodeFlags_.default_open):
            params_section(state, animated)
        if imgui.collapsing_header("appearance", imgui.TreeNodeFlags_.default_open):
            look_section(state)
        if imgui.collapsing_header("animation", imgui.TreeNodeFlags_.default_open):
            animation_section(state)
        if imgui.collapsing_header("output", imgui.TreeNodeFlags_.default_open):
            output_section(state)
        imgui.separator()
        stats_section(state)
        if state.message:
            if state.message_error:
                imgui.push_style_color(imgui.Col_.text, _ERROR)
            imgui.text_wrapped(state.message)
            if state.message_error:
                imgui.pop_style_color()
    finally:
        imgui.pop_item_width()
        imgui.end()


def progress_overlay(state: AppState) -> None:
    """While a design is built: what is happening and for how long (the old design stays)."""
    if not state.build_running:
        return
    vp = imgui.get_main_viewport()
    x = vp.work_pos.x + (PANEL_WIDTH * state.ui_scale if state.show_ui else 0.0) + 12.0
    imgui.set_next_window_pos((x, vp.work_pos.y + 12.0), imgui.Cond_.always)
    imgui.set_next_window_bg_alpha(0.8)
    flags = (
        imgui.WindowFlags_.no_decoration
        | imgui.WindowFlags_.always_auto_resize
        | imgui.WindowFlags_.no_inputs
        | imgui.WindowFlags_.no_focus_on_appearing
        | imgui.WindowFlags_.no_nav
    )
    imgui.begin("##progress", None, flags)
    imgui.text(f"building {state.build_label}")
    # the step and the engine's stage, count, rate and ETA (viewer/builder.py's Progress)
    imgui.text(state.build_stage)
    frac = min(state.build_fraction, 0.99)
    imgui.progress_bar(frac, (260.0, 0.0), f"{100 * frac:.0f} %")
    imgui.text_disabled(f"{state.build_elapsed:.1f} s")
    imgui.end()


def help_overlay(state: AppState) -> None:
    """The keyboard and mouse reference (F1 or ? toggles it)."""
    if not state.show_help:
        return
    vp = imgui.get_main_viewport()
    centre = (vp.work_pos.x + vp.work_size.x / 2, vp.work_pos.y + vp.work_size.y / 2)
    imgui.set_next_window_pos(centre, imgui.Cond_.always, (0.5, 0.5))
    imgui.set_next_window_bg_alpha(0.92)
    flags = imgui.WindowFlags_.always_auto_resize | imgui.WindowFlags_.no_collapse
    _, still = imgui.begin("keys and mouse", True, flags)
    if imgui.begin_table("##keys", 2):
        for sc in SHORTCUTS:
            if not sc.label:
                continue
            imgui.table_next_row()
            imgui.table_next_column()
            imgui.text(sc.label)
            imgui.table_next_column()
            imgui.text(sc.does)
        for what, does in MOUSE_HELP:
            imgui.table_next_row()
            imgui.table_next_column()
            imgui.text(what)
            imgui.table_next_column()
            imgui.text(does)
        imgui.end_table()
    imgui.end()
    if still is False:
        state.show_help = False


__all__ = [
    "animation_section",
    "control_panel",
    "edit_record",
    "editor_section",
    "help_overlay",
    "look_section",
    "output_section",
    "params_section",
    "progress_overlay",
    "source_section",
]
