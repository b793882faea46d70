"""A design on the sphere drawn as a globe.

``view`` is how the unit sphere is seen (no GL; ``shaders/globe.glsl`` does the same);
``draw`` draws the pattern layer's runs and faces of a sphere design; ``back`` draws the back
hemisphere at half resolution; ``cull`` sends each hemisphere's pass only what faces it;
``dense`` divides long runs and large faces so their chords follow the sphere; ``faces`` and
``fill`` triangulate and draw the faces; ``deviation`` is the regularity style on a globe.
"""
