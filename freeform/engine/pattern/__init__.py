"""From a packing to the drawn pattern: selection, patch, motifs, strands (paper §4.3–§5, §8).

``selection`` keeps the interior circles that become rosettes; ``arcs`` and ``patch`` build the
cyclic polygons and the filler pentagons, linear in τ; ``motifs`` puts wheel stars in the
cyclic polygons and polygons-in-contact motifs in the fillers, for any (τ, θ); ``strands`` joins
the segments into strands, finds crossings, interlaces them and traces the faces, through the
compiled ``walks``. ``tuning`` gives chosen rosettes their own τ, α and colour; ``fallbacks``
reports fillers whose motif had to bend; ``finish`` pares a drawing to whole rosettes;
``wallpaper`` lays copies of a periodic design's period over a window. ``sphere`` holds the
same stages on the sphere, where every point is a unit vector.
"""
