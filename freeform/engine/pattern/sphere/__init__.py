"""The pattern stages on the sphere: every point a unit vector, lines along great circles.

The planar combinatorial tables are built unchanged from a topology-only stand-in of the sphere
complex; only the coordinates differ. ``patch`` slerps the polygons by τ, ``motifs`` places the
spherical wheel stars and solves the fillers' apexes in gnomonic charts (``kernels`` holds the
compiled pass of that), and ``strands`` traces strands, crossings and faces on the sphere.
"""
