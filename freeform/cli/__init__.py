"""The ``freeform`` command line: one entry point, one module per command.

Modules, from the top: ``main`` (the entry point: the command table ``COMMANDS``, one-line
errors, exit statuses); the commands ``render``, ``export``, ``bench``, ``view``, ``quality`` and
``video``, each with ``add_command(subparsers, design_options)``; the helpers they share, which
import nothing above them: ``args`` (the design, appearance and animation options, and reading
them back into ``Source``, ``Params``, designs and ``Look``), ``globe`` (``--view`` and which
designs are globes: render and video), ``values`` (text read and checked against the limits:
``--size``, ``--window``, ``--grid``, ...), ``flags`` (flags generated from the field metadata of
``Params`` and ``Look``) and ``progress`` (the engine's progress on stderr). ``peak`` runs a
command and reports its peak memory (the benchmarks use it).

Command modules import the heavy parts (the engine's stages, the renderer's drawing, the viewer)
inside their functions, so that ``freeform --help`` builds its parser without them.
"""
