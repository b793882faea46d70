"""Tolerances shared by the engine and its tests, so both judge geometry by the same numbers."""

#: Newton stops when the worst interior angle-sum error is below this (radians).
ANGLE_SUM_TOL = 1e-10
#: Worst relative tangency error | |ci-cj| - (ri+rj) | / (ri+rj) a packing may have.
TANGENCY_TOL = 1e-9
#: Collins-Stephenson and Newton radii must agree to this (relative).
SOLVER_AGREEMENT_TOL = 1e-8
#: A fast (tau, theta) update must equal a full rebuild to this (absolute, in packing units).
UPDATE_TOL = 1e-12
#: Generic geometric tolerance, relative to the local circle radius (inside tests, collinearity).
GEOM_TOL = 1e-9
