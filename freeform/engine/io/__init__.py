"""Files in and out, bounded before anything of their size is allocated.

``encode`` writes the design file (JSON, see docs/formats.md: a recipe, and with ``columns``
its derived geometry, one array per column); ``decode`` reads design and
complex files back (gzip, bounded nesting and numbers through ``bounded_json``); ``sphere``
writes and reads designs on the sphere; ``atomic`` writes any output through a temporary file
renamed over the target, so that nothing is ever half-written.
"""
