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

from freeform.lazy import first_use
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


def _library():
    from freeform import library

    return library


__getattr__, __dir__ = first_use(__name__, globals(), __all__, _library)
