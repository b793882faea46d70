"""The live viewer (``freeform view``): a glfw window, moderngl drawing, an imgui panel.

Modules, from the bottom: ``animation`` (τ/θ motion, pure), ``camera`` (pan/zoom, pure),
``playlist`` and ``exhibition`` (what an exhibition shows and when, pure), ``builder`` (designs
built on a worker thread), ``state`` (the one application state object), ``keys`` (the shortcut
table), ``drawing`` (the per-frame GPU drawing and pattern textures), ``panel`` (imgui panels
generated from parameter metadata), ``app`` (window, frame loop, recovery), ``cli`` (the
``view`` subcommand), ``bench`` (the ``viewer`` section of ``freeform bench``).

Importing this package opens no window and creates no GL context.
"""
