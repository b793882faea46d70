"""Engine exceptions. Each names the stage and the element (vertex, face, parameter) at fault."""


class FreeformError(Exception):
    """Base class: every error the engine raises on bad input is one of these."""


class ComplexError(FreeformError):
    """The triangulation is not a valid complex (names the face or vertex)."""


class PackingError(FreeformError):
    """The circle packing could not be computed to the required accuracy."""


class ParameterError(FreeformError):
    """A parameter (tau, theta, layers, ...) is out of its valid range."""


class DesignFileError(FreeformError):
    """A design or complex file cannot be read (names the file and the field)."""
