"""The one error of the shapes package."""

from __future__ import annotations

from freeform.engine.errors import FreeformError


class RegionError(FreeformError):
    """A region (or the points, or a centrepiece request) cannot be used; names file and place."""
