"""The pattern layer in the plane (and the Poincaré disk) on the GPU.

``layer`` is the ``PatternLayer`` record (strands, faces, one frame's point table; no GL);
``runs`` cuts strands into straight runs with their joints and cuts; ``instances`` and
``tables`` build the per-run instance tables for the shaders; ``pattern`` is the prepared
layer on the GPU (``PreparedPattern``: its stroke and face buffers, per-frame uploads), with
two collaborators: ``copies`` (drawn once, or a wallpaper's period once per copy as GL
instances) and ``thin_bands`` (bands too thin for a ribbon drawn as lines); ``interlace`` and
``strokes`` build band and stroke geometry on the CPU for explicit layers; ``live`` is the
per-frame path of the viewer; ``api`` draws explicit geometry in one call.
"""
