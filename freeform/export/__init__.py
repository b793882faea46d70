"""Files out of a drawing: ``png`` (rendered through the GPU path, tiled and streamed) and
``svg`` (the same composition as vectors; ``vector`` holds the band geometry it writes)."""
