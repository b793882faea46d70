"""How good a patch is (paper §8, "Choosing a scale factor").

``regularity`` is Zabrodsky's continuous symmetry measure of one polygon; ``deviation``
measures the drawn fillers of a design with it and sweeps τ; ``autotau`` chooses a τ per cyclic
polygon that minimises the total error (the paper's future work); ``sphere`` measures fillers on
the sphere in their gnomonic charts.
"""
