"""What to draw, as data: a design and its resolved look composed into layers, before any GL.

``records`` holds the plain records (``Scene``, ``LineLayer``, ``Background``); ``compose``
turns a design and its ``render.style.resolved.ResolvedStyle`` into a scene of pattern layers;
``layers`` turns explicit geometry into pattern layers; ``faces`` colours and triangulates
faces; ``frame`` clips a design to a frame and draws its border; ``overlays`` draws the
pipeline's stages (complex, packing, patch); ``deviation`` is the style that colours fillers by
regularity; ``view`` is the world → pixel transform and the tiles a large image is cut into.
"""
