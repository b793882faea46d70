"""Freeform rosettes: freeform and periodic Islamic geometric patterns after Lin & Kaplan.

``import freeform as ff`` is the library (docs/library.md)::

    d = ff.design(points=300, tau=0.7)   # a Design: numpy arrays, render, save, with_params
    d.save("rosettes.png")

Its names (``ff.design``, ``ff.load``, ``ff.Design``, ``ff.Params``, ``ff.Look``, ...) come from
:mod:`freeform.library`, imported on first use, so that importing the package (the command
line's ``freeform --help``) stays cheap. The package is layered: ``freeform.engine`` is pure
numpy/scipy geometry (it never imports GL, glfw or imgui); ``freeform.render`` draws engine
designs with moderngl; ``freeform.export`` writes files; ``freeform.library`` is the API above
them; ``freeform.viewer`` is the live window; ``freeform.cli.main`` is the ``freeform`` command.
"""

from freeform.version import __version__ as __version__

#: the library's names (:mod:`freeform.library`), imported on first use
__all__ = [
    "Design",
    "FreeformError",
    "Look",
    "Model",
    "ParameterError",
    "Params",
    "Source",
    "design",
    "generators",
    "load",
    "palettes",
    "styles",
]


def __getattr__(name: str):
    """A name of the library, from :mod:`freeform.library` on first use (PEP 562)."""
    if name not in __all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from freeform import library

    value = getattr(library, name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
