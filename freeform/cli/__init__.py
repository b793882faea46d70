"""The ``freeform`` command line: one entry point, one module per command.

``main`` builds the parser from the command table and turns every expected error into one
line with status 2; ``flags`` generates flags from the field metadata of ``Params`` and
``Look``; ``values`` and ``shape_flags`` read the values that need checking; ``progress`` prints
the engine's progress on stderr. Commands: ``view``, ``quality``, ``video``, ``render_globe``
(render and video of globes); ``peak`` runs a command and reports its peak memory.
"""
