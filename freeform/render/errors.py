"""Rendering exceptions.

``RenderError`` derives from the engine's ``FreeformError`` so that the command line and the viewer
can catch every user-facing failure with one ``except`` clause and show its message.
"""

from __future__ import annotations

from freeform.engine.errors import FreeformError


class RenderError(FreeformError):
    """OpenGL is missing or unusable, or a render request is invalid (the message says which)."""


class ShaderError(RenderError):
    """A shader failed to load, compile or link; the message names the shader file(s) at fault."""
