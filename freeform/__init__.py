"""Freeform rosettes: freeform and periodic Islamic geometric patterns after Lin & Kaplan.

The package is layered: ``freeform.engine`` is pure numpy/scipy geometry (it never imports GL,
glfw or imgui); ``freeform.render`` draws engine designs with moderngl; ``freeform.viewer`` is the
live window; ``freeform.cli.main`` is the ``freeform`` command.
"""

__version__ = "0.1.0"
