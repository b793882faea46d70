"""Files out of a drawing, each resolving the look once (``render.style.resolved``) and drawing
the composition it makes (``render.scene.compose``): ``png`` (rendered through the GPU path,
tiled and streamed), ``svg`` (the same composition as vectors; ``vector`` holds the band
geometry it writes, ``cut`` the outlines of ``--svg-mode cut``), ``tile`` (a periodic design's
seamless tile), ``globe`` (a design as a globe: its PNG and the SVG of its visible side) and
``video`` (the τ/θ animation as a seamless loop)."""
