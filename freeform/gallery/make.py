"""The whole gallery: check the folder, make the figures asked for, write the manifest and the
page. The manifest is written first (marking the folder as a gallery's) and again after every
figure, so a run that is stopped leaves a folder that the next run accepts and completes."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from freeform.engine.errors import ParameterError
from freeform.gallery.figures import FIGURES, by_id
from freeform.gallery.folder import INDEX, MANIFEST, check_folder, manifest_text
from freeform.gallery.index import page
from freeform.gallery.run import make_figure


def figures_named(only: list[str] | None):
    """The figures to make: all, or those ``only`` names (an unknown one is refused by name)."""
    if not only:
        return FIGURES
    try:
        return by_id(only)
    except KeyError as e:
        raise ParameterError(
            f"--only: no figure {e.args[0]!r}; the figures are {', '.join(f.id for f in FIGURES)}"
        ) from None


def make_gallery(
    folder: Path,
    quick: bool,
    flags: dict[str, str],
    only: list[str] | None = None,
    say: Callable[[str], None] = print,
) -> dict[str, Any]:
    """Make the figures into ``folder``; returns the manifest's figures by id. ``flags``: each
    option's command-line flag (``cli.args.flag_names``), for the commands shown."""
    from freeform.engine.io.atomic import atomic_write
    from freeform.version import __version__

    figures = figures_named(only)
    if any(f.kind == "sweep" for f in figures):  # a missing matplotlib is said before any work
        from freeform.quality.plot import check_plotting

        check_plotting()
    made = check_folder(folder)
    folder.mkdir(exist_ok=True)
    atomic_write(folder / MANIFEST, manifest_text(made, __version__))
    for i, fig in enumerate(figures, 1):
        entry = make_figure(fig, folder, quick, flags)
        made[fig.id] = entry
        atomic_write(folder / MANIFEST, manifest_text(made, __version__))
        say(f"[{i}/{len(figures)}] {fig.id}: {fig.paper} ({entry['seconds']:.1f} s)")
    any_quick = any(e.get("quick") for e in made.values())
    atomic_write(folder / INDEX, page(made, __version__, any_quick))
    return made
