"""How a design looks: the ``Look`` record, palettes, and widths on screen.

``look`` holds the :class:`Look` record and its field metadata (which generates the flags and
the panel); ``palettes`` the built-in colour schemes; ``band_widths`` the rule that turns world
widths into legible widths in pixels (mirrored in ``shaders/stroke.glsl``); ``per_rosette`` the
appearance that varies per rosette (local band widths, tuned colours).
"""
