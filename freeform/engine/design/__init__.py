"""The pipeline as a whole: a complex and parameters in, a design out.

``planar`` builds the structure once (packing, selection, patch, motif and strand tables) and
evaluates coordinates for a new (τ, θ) in a few vectorised passes, for the plane and the
Poincaré disk; ``sphere`` does the same on the sphere.
"""
