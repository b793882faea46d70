"""The pipeline as a whole: a complex and parameters in, a design out.

``planar`` builds the structure once (packing, selection, patch, motif and strand tables) and
evaluates coordinates for a new (τ, θ) in a few vectorised passes, for the plane and the
Poincaré disk; ``sphere`` does the same on the sphere. ``protocol`` says what every design
offers (:class:`~.protocol.DesignProtocol`) and the capabilities (``is_globe``, ``periodic``,
``geometry_kind``) that code asks instead of a design's type; ``arrays`` gives a design's
geometry as numpy arrays (rosettes, strands, crossings, faces, polygons).
"""
