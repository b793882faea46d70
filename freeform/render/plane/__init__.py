"""The pattern layer in the plane (and the Poincaré disk) on the GPU.

``runs`` cuts strands into straight runs with their joints and cuts; ``instances`` and
``tables`` build the per-run instance tables for the shaders; ``pattern`` is the prepared
pattern layer (its upload, per-frame updates, instanced copies and the thin-band path);
``interlace`` and ``strokes`` build band and stroke geometry on the CPU for explicit layers;
``live`` is the per-frame path of the viewer; ``api`` draws explicit geometry in one call.
"""
