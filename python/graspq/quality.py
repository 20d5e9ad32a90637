"""Grasp quality measures on contacts given as numpy arrays (world frame, SI units).

``epsilon`` (Ferrari-Canny Q_eps of GWS_S, GWS_F, GWS_U), ``realizable_forces`` (joint torque
limits -> contact force bounds), ``pcr``, ``pgr`` and ``internal_forces`` (Pozzi et al. 2017).
Definitions and conventions: docs/measures.md, docs/robustness.md.
"""

from . import _graspq as _g

_q = _g.quality

epsilon = _q.epsilon
realizable_forces = _q.realizable_forces
pcr = _q.pcr
pgr = _q.pgr
internal_forces = _q.internal_forces
EpsilonResult = _q.EpsilonResult
Conventions = _q.Conventions
RealizableForces = _q.RealizableForces
InternalForceBasis = _q.InternalForceBasis
PcrResult = _q.PcrResult
PgrResult = _q.PgrResult

__all__ = ["epsilon", "realizable_forces", "pcr", "pgr", "internal_forces", "EpsilonResult",
           "Conventions", "RealizableForces", "InternalForceBasis", "PcrResult", "PgrResult"]
