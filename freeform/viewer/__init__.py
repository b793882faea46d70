"""The live viewer (``freeform view``): a glfw window, moderngl drawing, an imgui panel.

Modules, from the bottom: ``camera`` (pan/zoom, pure) and ``globe`` (the globe's camera and its
drawing), ``exhibition/`` (``playlist``: what an exhibition shows; ``schedule``: when, pure),
``solver`` (auto τ's optimiser in a worker process), ``builder`` (the worker thread: new designs
as ``engine.model.Model`` s, and the models' background work), ``state`` (the one application
state object), ``keys`` (the shortcut table), ``drawing`` (the per-frame GPU drawing, the
pattern textures, the ``Picture`` joining them), ``panel`` (imgui panels generated from
parameter metadata and the generator table), ``window`` (glfw, the GL context, imgui's
backends, recovery from failed frames), ``input`` (mouse and keys, through the ``KEY_OPS``
table), ``actions`` (what the panel asks for, through the ``HANDLERS`` table), ``edit/`` (edit
mode: ``carrier`` maps the drawing onto the packing, ``editor`` turns input into edits),
``remote/`` (OSC remote control: the address table, the UDP thread that only queues, what each
message does at the start of a frame), ``options`` (how the window runs, frame hooks), ``app``
(the frame loop and the design on screen), ``bench/`` (the viewer's sections of ``freeform
bench``). The animation of τ and θ is ``freeform.engine.animation`` (the video export uses it
too); the ``view`` subcommand is ``freeform.cli.view``.

A value of θ moves like this: the panel (or the arrow keys, ``input``, or an OSC ``/theta``,
``remote``) sets ``state.params``; ``app.App.frame`` samples the animation into
``state.live``; ``drawing.Picture.update`` asks the model for the design at it (``Model.live``
→ ``engine.design.planar.evaluate`` → the motif evaluation) and uploads the new coordinates
(``drawing.update``) for the shaders.

Importing this package opens no window and creates no GL context.
"""
