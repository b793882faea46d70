"""How a design looks: the ``Look`` record, palettes, and widths on screen.

``look`` holds the :class:`Look` record and its field metadata (which generates the flags and
the panel); ``palettes`` the built-in colour schemes and the colouring of faces by class;
``resolved`` resolves a look once for one drawing (``ResolvedStyle``: the palette, background,
ℓ, the stroke, every face's colour, local widths), the record that composition and every writer
read; ``stroke`` the ``StrokeStyle`` record (widths in world units, and as drawn at a scale);
``band_widths`` the rule that turns world widths into legible widths in pixels (mirrored in
``shaders/stroke.glsl``); ``per_rosette`` the appearance that varies per rosette (local band
widths, colours by order or size).
"""
