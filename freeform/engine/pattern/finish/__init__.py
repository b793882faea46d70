"""The finish of a freeform design's edge: the drawing pared to whole rosettes.

``rosettes`` decides what is kept (each star with its full ring of petals, the tips joined and
mitred) and ``kernels`` holds the compiled walks that cut the strands at the kept edge.
"""
