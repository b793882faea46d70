"""Quality of freeform patches (paper §8): the ``freeform quality`` command, the ``deviation``
drawing style and the sweep plot. The numbers come from :mod:`freeform.engine.quality.deviation`,
:mod:`freeform.engine.quality.regularity` and :mod:`freeform.engine.quality.autotau`; this package
only presents them (and may import matplotlib and the renderer, which the engine must not)."""
