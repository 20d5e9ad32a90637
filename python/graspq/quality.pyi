# Type stubs of graspq.quality (shipped with the package; checked by tests/python/test_stubs.py).
# Frames and units: positions/normals/Jacobians in world components [m, m/rad]; forces [N];
# wrenches w = [f; (p - c) x f / rho] in N.
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Scalar = Union[float, int]
PerContact = Union[Scalar, ArrayLike]

class Conventions:
    @property
    def reference_point(self) -> np.ndarray: ...  # (3,), world [m]
    @property
    def reference_point_source(self) -> str: ...
    @property
    def torque_radius(self) -> float: ...  # [m]
    @property
    def torque_radius_source(self) -> str: ...
    @property
    def force_bound(self) -> str: ...
    @property
    def cone(self) -> str: ...
    @property
    def edges(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...

class EpsilonResult:
    @property
    def space(self) -> str: ...
    @property
    def status(self) -> str: ...  # force_closure | not_force_closure | degenerate | undecided
    @property
    def force_closure(self) -> bool: ...
    converged: bool
    lower: float  # [N]
    upper: float  # [N]
    value: float  # [N]
    @property
    def weakest_direction(self) -> np.ndarray: ...  # (6,)
    @property
    def certificate(self) -> Optional[np.ndarray]: ...  # (6,) or None
    certificate_support: float
    zero_tolerance: float
    relative_tolerance: float
    rank: int
    support_queries: int
    hull_vertices: int
    hull_facets: int
    hull_rebuilds: int  # qhull failures recovered by rebuilding the hull in one batch
    skipped_support_points: int  # support points the hull could not take (bounds stay certified)
    seconds: float
    conventions: Conventions
    def to_dict(self) -> Dict[str, Any]: ...

class RealizableForces:
    @property
    def max_normal_force(self) -> np.ndarray: ...  # (n,) [N]
    limiting_joint: List[int]
    finger_of_contact: List[int]
    fingers: List[str]

class InternalForceBasis:
    @property
    def basis(self) -> np.ndarray: ...  # (3n, d)
    dimension: int
    rank_grasp_matrix: int
    @property
    def singular_values(self) -> np.ndarray: ...
    threshold: float
    def to_dict(self) -> Dict[str, Any]: ...

class PcrResult:
    @property
    def status(self) -> str: ...
    @property
    def method(self) -> str: ...
    value: float
    min_margin: float
    sigma_max_right_inverse: float
    bicchi_cost: float
    internal_force_dimension: int
    rank_grasp_matrix: int
    @property
    def force_world(self) -> np.ndarray: ...  # (3n,) [N]
    @property
    def internal_force_world(self) -> np.ndarray: ...
    @property
    def margins(self) -> List[Dict[str, Any]]: ...
    @property
    def active(self) -> List[Dict[str, Any]]: ...
    @property
    def states(self) -> List[str]: ...

class PgrResult:
    @property
    def status(self) -> str: ...
    value: float
    @property
    def best_combination(self) -> List[str]: ...
    best_index: int
    best: PcrResult
    total: int
    evaluated: int
    pruned_rank: int
    pruned_bound: int
    unexplored: int
    upper_bound: float
    seconds: float

def epsilon(positions: ArrayLike, normals: ArrayLike, *, friction: PerContact = 0.5,
            max_force: PerContact = 1.0, torsional_friction: PerContact = 0.0,
            soft_finger: bool = False, tangents: Optional[ArrayLike] = None,
            fingers: Optional[Sequence[str]] = None, links: Optional[Sequence[str]] = None,
            reference_point: Optional[ArrayLike] = None, torque_radius: Optional[Scalar] = None,
            force_bound: str = "normal", cone: str = "linear", edges: int = 8,
            actuation: Optional[ArrayLike] = None, object_center_of_mass: Optional[ArrayLike] = None,
            object_surface_radius: Optional[Scalar] = None, space: str = "F",
            relative_tolerance: Optional[float] = None, max_support_queries: int = 20000) -> EpsilonResult: ...

def realizable_forces(positions: ArrayLike, normals: ArrayLike, jacobians: ArrayLike,
                      joint_torque_limits: ArrayLike, *,
                      fingers: Optional[Sequence[str]] = None) -> RealizableForces: ...

def internal_forces(positions: ArrayLike, normals: ArrayLike, hand_jacobian: ArrayLike, *,
                    friction: PerContact = 0.5, max_force: PerContact = 1.0,
                    reference_point: Optional[ArrayLike] = None, torque_radius: Optional[Scalar] = None,
                    joint_stiffness: Optional[ArrayLike] = None, contact_stiffness: Optional[ArrayLike] = None,
                    synergies: Optional[ArrayLike] = None, activated_synergies: int = -1,
                    min_force: float = 0.0, external_wrench: Optional[ArrayLike] = None,
                    limit_force_magnitude: bool = True) -> InternalForceBasis: ...

def pcr(positions: ArrayLike, normals: ArrayLike, hand_jacobian: ArrayLike, *,
        friction: PerContact = 0.5, max_force: PerContact = 1.0,
        reference_point: Optional[ArrayLike] = None, torque_radius: Optional[Scalar] = None,
        joint_stiffness: Optional[ArrayLike] = None, contact_stiffness: Optional[ArrayLike] = None,
        synergies: Optional[ArrayLike] = None, activated_synergies: int = -1,
        min_force: float = 0.0, external_wrench: Optional[ArrayLike] = None,
        limit_force_magnitude: bool = True, method: str = "exact", bicchi_k: float = 0.001) -> PcrResult: ...

def pgr(positions: ArrayLike, normals: ArrayLike, hand_jacobian: ArrayLike, *,
        friction: PerContact = 0.5, max_force: PerContact = 1.0,
        reference_point: Optional[ArrayLike] = None, torque_radius: Optional[Scalar] = None,
        joint_stiffness: Optional[ArrayLike] = None, contact_stiffness: Optional[ArrayLike] = None,
        synergies: Optional[ArrayLike] = None, activated_synergies: int = -1,
        min_force: float = 0.0, external_wrench: Optional[ArrayLike] = None,
        limit_force_magnitude: bool = True, method: str = "exact", bicchi_k: float = 0.001,
        max_evaluations: int = 0, time_limit: float = 0.0, threads: int = 1) -> PgrResult: ...
