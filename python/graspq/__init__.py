"""graspq: grasp quality measures (Q_eps of GWS_S/F/U, PCR, PGR) and hand/object models, from numpy.

A view of the graspq C++ libraries (pybind11): the numbers are the library's, the same as the
``graspq`` command line tool prints. Conventions: SI units (m, N, N m, rad); every position, normal
and Jacobian is in world components unless a docstring says otherwise (object queries are in the
object frame O); wrenches are w = [f; (p - c) x f / rho] in N. See docs/python.md.

Errors: invalid input raises :class:`InputError` (a ``ValueError``) with the CLI's message; a broken
internal invariant raises :class:`InternalError` (a ``RuntimeError``).
"""

from . import _graspq
from ._graspq import (Grasp, Hand, InputError, InternalError, Object, PlannedGrasp, PlanResult, RankResult,
                      plan, rank)
from . import quality

__version__ = _graspq.__version__

__all__ = ["Grasp", "Hand", "Object", "InputError", "InternalError", "PlannedGrasp", "PlanResult", "RankResult",
           "plan", "rank", "quality", "__version__"]
