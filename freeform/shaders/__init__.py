"""GLSL sources shipped with the package, loaded by ``freeform.render.gl.shaders``.

``*.vert`` / ``*.frag`` are stages; ``*.glsl`` are shared snippets, registered as moderngl
includes under their stem (``view.glsl`` → ``#include "view"``). Every file opens with a header
comment naming its inputs (with units: pixels, world units, ...) and outputs; a stage's header
also names the uniforms its snippets declare, so that it alone says what its program takes.
"""
