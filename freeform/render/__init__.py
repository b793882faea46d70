"""GPU rendering of freeform designs with moderngl (headless through EGL, or in the viewer).

Layers of this package, from the bottom:

- ``context``: the one place GL contexts are created (``headless_context``, ``window_context``);
- ``shaders``: the cached loader of ``freeform/shaders`` (includes, ``#define`` variants);
- ``view``: world → pixel transforms and tiles; ``strokes``: segments/polylines → instances;
- ``scene``: layers and styles as plain data; ``gpu``: ``Renderer`` and ``Target``;
- ``offscreen``: tiled, streamed renders to numpy and PNG; ``png``: the PNG writer;
- ``api``: ``render_lines`` and friends; ``bench``: frame-rate measurements.

Importing this package creates no GL context.
"""
