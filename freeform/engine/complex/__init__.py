"""The complex (paper §4.1): the triangulation a design grows from, and where it comes from.

``triangulation`` holds the :class:`Complex` record and its construction (orientation, derived
topology, rejection of non-manifold input); ``topology`` the derived combinatorics (flowers,
boundary, depth); ``validation`` checks faces and vertices from untrusted input. Generators:
``generators`` (Delaunay of random points, triangular and square lattices, the gadget grid, the
bowtie star), ``sampling`` (their point samplers), ``points`` (Delaunay of a user's points),
``torus`` (toroidal complexes, paper §6), ``hyperbolic`` (the {3,q} triangulations for the
Poincaré disk), ``sphere`` (triangulated spheres). ``gadgets`` marks square and bowtie gadgets
(paper §5), ``random_gadgets`` places them at random, ``edits`` edits a complex by hand.
"""
