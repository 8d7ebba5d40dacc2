"""
graspopt's C++ core
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['BracketResult', 'Candidate', 'CandidatePoint', 'Clearance', 'ConeApproximation', 'ConeModel', 'Contact', 'ContactKind', 'ContinuousGrasp', 'ConvexPolyhedron', 'Evaluation', 'Finger', 'FingerPose', 'FingerState', 'FingerTrack', 'GeneralIk', 'GeneralIkResult', 'GraspInstance', 'Hand', 'HandModel', 'IkOptions', 'IkResult', 'IkSolver', 'IkStatus', 'JOINT_LIMIT_TOLERANCE', 'Link', 'LpWorkspace', 'MassProperties', 'Object', 'Objective', 'Obstacle', 'RefineProblem', 'RefineResult', 'RequiredSets', 'Scenario', 'SearchResult', 'SearchSpace', 'Shape', 'Space', 'VertexLp', 'VertexResult', 'VertexStatus', 'WrenchVertex', 'assemble_grasp', 'axis_rotation_accelerations', 'axis_rotation_workspace', 'ball_in_hull_radius', 'box_face_candidates', 'box_mass_properties', 'box_mesh', 'box_polyhedron', 'check_closed_mesh', 'contact_jacobian', 'convex_hull', 'cylinder_candidates', 'cylinder_mass_properties', 'cylinder_mesh', 'diagnose', 'epsilon_quality', 'evaluate', 'face_lattice_candidates', 'finger_state', 'friction_cone_generators', 'grasp_matrix', 'gravity_cap_wrenches', 'half_circle_wrenches', 'inverse_kinematics', 'inverse_kinematics_planar', 'load_hand', 'load_mesh', 'load_urdf_fingers', 'lp_solve', 'max_radius', 'mesh_mass_properties', 'mesh_surface_candidates', 'per_edge_candidates', 'planar_pose', 'planar_rotation_about', 'point_dim', 'polygon_inertia', 'polyhedron_mass_properties', 'polyhedron_mesh', 'primitive_wrenches', 'range_values', 'rectangle_object', 'refine', 'rod_link', 'rotation_accelerations', 'rotation_workspace', 'round_decimals', 'shape_clearance', 'side_candidates', 'solve', 'solve_bracket', 'solve_vertex', 'spaced_base', 'spherical_cap_directions', 'translation_grid_workspace', 'translation_workspace', 'urdf_fingers_from_string', 'with_palm_accelerations', 'wrench_dim']
class Space:
    """
    Members:
    
      PLANAR
    
      SPATIAL
    """
    PLANAR: typing.ClassVar[Space]
    SPATIAL: typing.ClassVar[Space]
    __members__: typing.ClassVar[dict[str, Space]]
    @typing.overload
    def __eq__(self, other: Space) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: Space) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class Link:
    """
    One link of a finger and the revolute joint at its start (link-frame vectors).
    """
    def __init__(self, tip: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], mass: typing.SupportsFloat | typing.SupportsIndex, com: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], inertia: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"], lower: typing.SupportsFloat | typing.SupportsIndex, upper: typing.SupportsFloat | typing.SupportsIndex, axis: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"] = ..., radius: typing.SupportsFloat | typing.SupportsIndex = 0.0, torque_limit: typing.SupportsFloat | typing.SupportsIndex = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def axis(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @axis.setter
    def axis(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def com(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @com.setter
    def com(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def inertia(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @inertia.setter
    def inertia(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> None:
        ...
    @property
    def lower(self) -> float:
        ...
    @lower.setter
    def lower(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mass(self) -> float:
        ...
    @mass.setter
    def mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def radius(self) -> float:
        ...
    @radius.setter
    def radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tip(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @tip.setter
    def tip(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def torque_limit(self) -> float:
        """
        τ_max of the joint (N m); inf: none
        """
    @torque_limit.setter
    def torque_limit(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def upper(self) -> float:
        ...
    @upper.setter
    def upper(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Finger:
    """
    A serial chain of revolute and prismatic joints on the hand base (a KDL chain), some possibly coupled (URDF <mimic>): its variables are its independent joints.
    """
    def __init__(self, links: collections.abc.Sequence[Link], mount: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ..., name: str = '') -> None:
        ...
    def full_configuration(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        every segment's joint value for the independent joints q
        """
    def gravity_basis(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        B(q) with g_r(q, g) = B(q) g.
        """
    def gravity_torques(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gravity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        g_r(q, g): torques holding the finger against gravity g (m/s²).
        """
    def joint_inertia(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        M_r(q).
        """
    def link_points(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Joint origins and the fingertip ((segments + 1) × 3), hand frame.
        """
    def point_jacobian(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], link: typing.SupportsInt | typing.SupportsIndex, point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Linear-velocity Jacobian (3 × joints) of a point attached to a link (a segment index).
        """
    def within_limits(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-09) -> bool:
        ...
    @property
    def coupled(self) -> bool:
        """
        True when some joint mimics another
        """
    @property
    def coupling(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        C (segments x joints) of q_full = C q + c0
        """
    @property
    def coupling_offset(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        c0 of q_full = C q + c0
        """
    @property
    def effort_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        τ_max per joint (N m; N for a prismatic joint); inf where none.
        """
    @property
    def joint_kinds(self) -> list[str]:
        """
        per independent joint, 'revolute' (rad, its torque N m) or 'prismatic' (m, its force N)
        """
    @property
    def joint_names(self) -> list[str]:
        """
        The URDF names of its independent joints, base first.
        """
    @property
    def joints(self) -> int:
        """
        the number of its variables (independent joints)
        """
    @property
    def links(self) -> list[Link]:
        """
        its Links (a hand of links; empty for a URDF finger)
        """
    @property
    def lower_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        each joint's lower limit (rad; m for a prismatic joint)
        """
    @property
    def mount(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        its first joint's frame in the palm frame (4x4)
        """
    @property
    def name(self) -> str:
        """
        its name (a URDF finger: its tip link's)
        """
    @property
    def planar(self) -> bool:
        """
        True when every joint is revolute and uncoupled, its axis along the palm's z, and every link in its plane z = 0
        """
    @property
    def reach(self) -> float:
        """
        the links end to end, each prismatic joint at its largest travel (m)
        """
    @property
    def segments(self) -> int:
        """
        the number of its chain's links (each with its joint): link_points has segments + 1
        """
    @property
    def upper_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        each joint's upper limit (rad; m for a prismatic joint)
        """
class IkStatus:
    """
    Members:
    
      OK
    
      UNREACHABLE
    
      OUTSIDE_LIMITS
    
      NO_CONVERGENCE
    """
    NO_CONVERGENCE: typing.ClassVar[IkStatus]
    OK: typing.ClassVar[IkStatus]
    OUTSIDE_LIMITS: typing.ClassVar[IkStatus]
    UNREACHABLE: typing.ClassVar[IkStatus]
    __members__: typing.ClassVar[dict[str, IkStatus]]
    @typing.overload
    def __eq__(self, other: IkStatus) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: IkStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class IkResult:
    def __bool__(self) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def solutions(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
        ...
    @property
    def status(self) -> IkStatus:
        ...
class CandidatePoint:
    def __init__(self, point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], normal: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def normal(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @normal.setter
    def normal(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def point(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @point.setter
    def point(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
class Object:
    """
    A rigid object (planar: a simple polygon; spatial: its closed surface too) with mass, inertia, friction and candidate points.
    """
    def __init__(self, vertices: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], mass: typing.SupportsFloat | typing.SupportsIndex, inertia: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"], friction: typing.SupportsFloat | typing.SupportsIndex, candidates: collections.abc.Sequence[CandidatePoint] = []) -> None:
        ...
    def mass_matrix(self, space: Space) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        M_B restricted to the space (D × D).
        """
    def placed_vertices(self, pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def candidates(self) -> list[CandidatePoint]:
        """
        the candidate contact points, each with its inward unit normal
        """
    @property
    def friction(self) -> float:
        """
        μ at every contact
        """
    @property
    def inertia(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        about its centre of mass (kg m², 3x3)
        """
    @property
    def mass(self) -> float:
        """
        kg
        """
    @property
    def surface(self) -> typing.Any:
        """
        Spatial: the closed surface in the object frame, (vertices N×3, outward triangles M×3); None for a planar object.
        """
    @property
    def vertices(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        planar: the polygon's vertices (hand frame at B_r); spatial: none
        """
class ContactKind:
    """
    Members:
    
      FINGERTIP
    
      ENVELOPING
    """
    ENVELOPING: typing.ClassVar[ContactKind]
    FINGERTIP: typing.ClassVar[ContactKind]
    __members__: typing.ClassVar[dict[str, ContactKind]]
    @typing.overload
    def __eq__(self, other: ContactKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ContactKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ConeApproximation:
    """
    Members:
    
      INSCRIBED
    
      CIRCUMSCRIBED
    """
    CIRCUMSCRIBED: typing.ClassVar[ConeApproximation]
    INSCRIBED: typing.ClassVar[ConeApproximation]
    __members__: typing.ClassVar[dict[str, ConeApproximation]]
    @typing.overload
    def __eq__(self, other: ConeApproximation) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ConeApproximation) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class Contact:
    """
    A frictional point contact (hand frame).
    """
    def __init__(self, finger: typing.SupportsInt | typing.SupportsIndex, link: typing.SupportsInt | typing.SupportsIndex, point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], normal: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], friction: typing.SupportsFloat | typing.SupportsIndex, kind: ContactKind = ContactKind.FINGERTIP) -> None:
        ...
    @property
    def finger(self) -> int:
        """
        the finger it belongs to (0-based)
        """
    @finger.setter
    def finger(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def friction(self) -> float:
        """
        μ at this contact
        """
    @friction.setter
    def friction(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kind(self) -> ContactKind:
        """
        "fingertip" or "enveloping"
        """
    @kind.setter
    def kind(self, arg0: ContactKind) -> None:
        ...
    @property
    def link(self) -> int:
        """
        the link that touches (0 = the link at the base)
        """
    @link.setter
    def link(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def normal(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        unit normal into the object
        """
    @normal.setter
    def normal(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def point(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        where it touches (hand frame, m)
        """
    @point.setter
    def point(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
class LpWorkspace:
    """
    Scratch memory of the LP solver and the last basis, for warm starts.
    Not to be shared between threads.
    """
    def __init__(self) -> None:
        ...
    def clear(self) -> None:
        """
        Forget the stored basis: the next solve starts cold.
        """
    def solve(self, c: typing.Any, A_eq: typing.Any = None, b_eq: typing.Any = None, A_ub: typing.Any = None, b_ub: typing.Any = None, lower: typing.Any = None, upper: typing.Any = None, cutoff: typing.SupportsFloat | typing.SupportsIndex = ..., warm_start: bool = True, max_iterations: typing.SupportsInt | typing.SupportsIndex = 5000) -> dict:
        """
        Solve an LP, warm-starting from the last basis when warm_start and the shape fits.
        
        min c.x  s.t.  A_eq x = b_eq,  A_ub x <= b_ub,  lower <= x <= upper.
        
        A_eq/A_ub: 2-D arrays with len(c) columns, or None for no rows.
        lower/upper: arrays, scalars, or None (lower None = 0, upper None = +inf, as in
        scipy.optimize.linprog); -inf/+inf bounds are allowed.
        cutoff: stop with status "cutoff" once the optimum is proved to exceed it; then
        "objective" is the proven lower bound.
        Returns a dict: status ("optimal", "infeasible", "unbounded", "cutoff",
        "iteration_limit", "numerical_failure"), objective, x (empty unless optimal),
        iterations (simplex pivots), warm_started.  Bad sizes or NaN raise ValueError.
        """
    def solve_batch(self, c: typing.Any, A_eq: typing.Any = None, B_eq: typing.Any = None, A_ub: typing.Any = None, B_ub: typing.Any = None, lower: typing.Any = None, upper: typing.Any = None, cutoff: typing.SupportsFloat | typing.SupportsIndex = ..., warm_start: bool = True, max_iterations: typing.SupportsInt | typing.SupportsIndex = 5000) -> dict:
        """
        Solve one matrix for many right-hand sides (rows of B_eq, B_ub) in C++, timing each solve.
        Returns a dict of per-solve arrays: status (list), objective, x (k x n, NaN unless optimal),
        iterations, seconds. With warm_start each solve starts from the previous basis.
        """
    @property
    def has_basis(self) -> bool:
        """
        True after an optimal solve (a basis is stored).
        """
class FingerState:
    """
    One finger in one configuration: M_r,i, B_i, contacts, J_i.
    """
    @property
    def contacts(self) -> list[Contact]:
        ...
    @property
    def gravity_basis(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def inertia(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def jacobian(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class GraspInstance:
    """
    A grasp at one pose: the matrices of eq. (8)-(9).
    """
    @property
    def G(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def J(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def contacts(self) -> list[Contact]:
        ...
    @property
    def gravity_basis(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def inertia(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def joints(self) -> list[int]:
        ...
    @property
    def object_inertia(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def object_origin(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def shared(self) -> list[tuple[int, int, float]]:
        """
        Actuators that drive two joints of the grasp, (leader, follower, multiplier) by joint index: the LP bounds τ_leader + multiplier τ_follower in place of the two and ties q̈_follower = multiplier q̈_leader.
        """
    @shared.setter
    def shared(self, arg1: collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex]]) -> None:
        ...
    @property
    def space(self) -> Space:
        ...
    @property
    def torque_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        τ_max per joint for the objective max_k |τ_k| / τ_max,k; empty: max_k |τ_k|
        """
    @torque_limits.setter
    def torque_limits(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
class ConeModel:
    approximation: ConeApproximation
    def __init__(self, sides: typing.SupportsInt | typing.SupportsIndex = 8, approximation: ConeApproximation = ConeApproximation.INSCRIBED) -> None:
        ...
    @property
    def sides(self) -> int:
        ...
    @sides.setter
    def sides(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class VertexStatus:
    """
    Members:
    
      OPTIMAL
    
      KINEMATICALLY_INCOMPATIBLE
    
      NO_EQUILIBRIUM
    
      CUTOFF
    """
    CUTOFF: typing.ClassVar[VertexStatus]
    KINEMATICALLY_INCOMPATIBLE: typing.ClassVar[VertexStatus]
    NO_EQUILIBRIUM: typing.ClassVar[VertexStatus]
    OPTIMAL: typing.ClassVar[VertexStatus]
    __members__: typing.ClassVar[dict[str, VertexStatus]]
    @typing.overload
    def __eq__(self, other: VertexStatus) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: VertexStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class VertexResult:
    """
    Subproblem 2's answer at one vertex.
    """
    def __repr__(self) -> str:
        ...
    @property
    def feasible(self) -> bool:
        ...
    @property
    def force(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def phi(self) -> float:
        ...
    @property
    def qdd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def status(self) -> VertexStatus:
        ...
    @property
    def tau(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class VertexLp:
    """
    The LP of one grasp instance; vertices change only its right-hand side.
    """
    def __init__(self) -> None:
        ...
    def prepare(self, instance: GraspInstance, cones: ConeModel = ...) -> None:
        ...
    def solve(self, acceleration: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], wrench: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gravity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], cutoff: typing.SupportsFloat | typing.SupportsIndex = ...) -> VertexResult:
        ...
    @property
    def problem(self) -> dict:
        """
        The LP as last solved (its right-hand side is the last vertex's), as numpy arrays.
        """
class Hand:
    """
    Fingers on one rigid base; mounts and base segments relative to the base point.
    """
    def __init__(self, fingers: collections.abc.Sequence[Finger], base_segments: collections.abc.Sequence[tuple[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]]] = []) -> None:
        ...
    @property
    def base_segments(self) -> list[tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]]:
        ...
    @property
    def fingers(self) -> list[Finger]:
        ...
    @property
    def urdf(self) -> HandModel:
        """
        The HandModel of a URDF hand ([hand] urdf = ...); None for a hand of links.
        """
class WrenchVertex:
    """
    A REFS vertex w_d and the gravity g̃ it counteracts.
    """
    def __init__(self, wrench: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gravity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def gravity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def wrench(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class RequiredSets:
    """
    RAS and REFS vertex lists, one list per pose.
    """
    def __init__(self, accelerations: collections.abc.Sequence[collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]]], wrenches: collections.abc.Sequence[collections.abc.Sequence[WrenchVertex]]) -> None:
        ...
    @property
    def accelerations(self) -> list[list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]]:
        ...
    @property
    def wrenches(self) -> list[list[WrenchVertex]]:
        ...
class SearchSpace:
    """
    Candidate base positions and step 1's tolerances.
    """
    def __init__(self, bases: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], grid_nx: typing.SupportsInt | typing.SupportsIndex = 0, grid_ny: typing.SupportsInt | typing.SupportsIndex = 0, enveloping_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.001, touch_tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-09) -> None:
        ...
    def palm(self, base: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        Base b's palm pose (4×4): its position, turned by its rotation.
        """
    @property
    def bases(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def enveloping_tolerance(self) -> float:
        ...
    @property
    def grid_nx(self) -> int:
        ...
    @property
    def grid_ny(self) -> int:
        ...
    @property
    def rotations(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        """
        Per base, the palm's orientation (3×3); empty: every palm unturned (planar: always empty).
        """
    @property
    def touch_tolerance(self) -> float:
        ...
class Candidate:
    """
    A candidate grasp: base position and one candidate point per finger.
    """
    def __init__(self, base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], points: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], rotation: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"] = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def base(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        the base (palm) position, hand frame (m)
        """
    @property
    def palm(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        The palm pose (4×4): base turned by rotation.
        """
    @property
    def points(self) -> list[int]:
        """
        per finger, the index of its candidate contact point
        """
    @property
    def rotation(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        The palm's orientation (spatial; the identity in the plane).
        """
class Objective:
    """
    What Subproblem 2 minimises at a vertex.
    
    Members:
    
      MAX_TORQUE : max_k |τ_k| (N m): the paper's
    
      MAX_TORQUE_RATIO : max_k |τ_k| / τ_max,k
    """
    MAX_TORQUE: typing.ClassVar[Objective]
    MAX_TORQUE_RATIO: typing.ClassVar[Objective]
    __members__: typing.ClassVar[dict[str, Objective]]
    @typing.overload
    def __eq__(self, other: Objective) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: Objective) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def label(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class Obstacle:
    """
    A static obstacle of the scene (a scenario file's [[obstacles]]).
    """
    @property
    def file(self) -> str:
        """
        mesh: the file it was read from
        """
    @property
    def frame(self) -> str:
        """
        "world" (fixed: the frame of the palm placements and the poses) or "object" (Σ_O, moving with the object)
        """
    @property
    def normal(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        plane: the unit normal pointing to the free side
        """
    @property
    def point(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        plane: a point on it
        """
    @property
    def pose(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        box, mesh: its pose in its frame (4x4)
        """
    @property
    def shape(self) -> str:
        """
        "plane", "box" or "mesh"
        """
    @property
    def size(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        box: side lengths
        """
    @property
    def surface(self) -> typing.Any:
        """
        mesh: (vertices, triangles) in its own frame, before `pose`; None for a plane or a box
        """
class Scenario:
    """
    Everything a search needs (validated on construction).
    """
    def __init__(self, name: str, space: Space, hand: Hand, object: Object, poses: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"]], sets: RequiredSets, search: SearchSpace, cones: ConeModel = ..., reference_pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ..., reference: Candidate | None = None, objective: Objective = Objective.MAX_TORQUE) -> None:
        ...
    def candidate_at(self, index: typing.SupportsInt | typing.SupportsIndex) -> Candidate:
        """
        The candidate with this index in the fixed order.
        """
    def with_cone_approximation(self, approximation: ConeApproximation) -> Scenario:
        """
        A copy with every friction cone replaced by the other m-sided pyramid (spatial).
        """
    @property
    def candidate_count(self) -> int:
        """
        the number of candidates in S_C (bases x ordered tuples of distinct points)
        """
    @property
    def cones(self) -> ConeModel:
        """
        how spatial friction cones are linearised (sides, approximation)
        """
    @property
    def hand(self) -> Hand:
        """
        the hand: fingers, base segments, URDF model
        """
    @property
    def name(self) -> str:
        """
        the scenario's name
        """
    @property
    def object(self) -> Object:
        """
        the object: shape, mass, inertia, friction, candidate points
        """
    @property
    def objective(self) -> Objective:
        """
        Objective.MAX_TORQUE or Objective.MAX_TORQUE_RATIO
        """
    @property
    def obstacles(self) -> list[Obstacle]:
        """
        the static obstacles (Obstacle each; [] when none)
        """
    @property
    def poses(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]]:
        """
        S_B: the object's poses (4x4, hand frame)
        """
    @property
    def reference(self) -> Candidate | None:
        """
        a reference grasp to compare with, or None
        """
    @property
    def reference_pose(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        B_r: the pose at which contacts are chosen (4x4)
        """
    @property
    def search(self) -> SearchSpace:
        """
        S_C: base positions (and palm rotations) to search
        """
    @property
    def sets(self) -> RequiredSets:
        """
        RAS and REFS: the required accelerations and wrenches, per pose
        """
    @property
    def space(self) -> Space:
        """
        Space.PLANAR or Space.SPATIAL
        """
    @property
    def torque_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        τ_max per joint (fingers in order) when the objective is MAX_TORQUE_RATIO; empty otherwise
        """
class FingerPose:
    """
    One finger at one pose: joints, link points, contacts, mechanics.
    """
    @property
    def contacts(self) -> list[Contact]:
        """
        its contacts: the fingertip first, then enveloping ones
        """
    @property
    def enveloping(self) -> list[int]:
        """
        per link, the object vertex it envelops, or -1
        """
    @property
    def points(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        One row per point: the joint origins, then the fingertip.
        """
    @property
    def q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        joint angles (rad)
        """
    @property
    def state(self) -> FingerState:
        """
        Its mechanics (None where they were not worked out).
        """
class FingerTrack:
    """
    One finger at B_r and at every pose.
    """
    @property
    def enveloping(self) -> bool:
        """
        True when a link envelops the object
        """
    @property
    def failed_pose(self) -> int:
        """
        the pose where it first failed (-1: at B_r)
        """
    @property
    def feasible(self) -> bool:
        """
        True when it passed step 1 at B_r and every pose
        """
    @property
    def poses(self) -> list[FingerPose]:
        """
        the finger at every pose of S_B (FingerPose each; empty when rejected)
        """
    @property
    def reference(self) -> FingerPose:
        """
        the finger at B_r (a FingerPose)
        """
    @property
    def rejection(self) -> str:
        """
        step 1's rule that rejected it ("none" when feasible)
        """
class Evaluation:
    """
    Step 1 and Subproblem 1 of one candidate.
    """
    def values_by_pose(self, scenario: Scenario) -> typing.Any:
        """
        The values as a (poses, RAS vertices, REFS vertices) array, or a list of one 2-D array per pose when the counts differ between poses; None when nothing was swept.
        """
    @property
    def candidate(self) -> Candidate:
        """
        the candidate evaluated
        """
    @property
    def enveloping(self) -> bool:
        """
        True when some link envelops the object
        """
    @property
    def feasible(self) -> bool:
        """
        True when step 1 passes and every vertex LP has a solution
        """
    @property
    def fingers(self) -> list[FingerTrack]:
        """
        per finger, its FingerTrack (at B_r and every pose)
        """
    @property
    def forces(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        contact forces at the worst vertex, every contact in finger order
        """
    @property
    def lp_solves(self) -> int:
        """
        vertex LPs solved
        """
    @property
    def reason(self) -> str:
        """
        why not feasible ("" when feasible)
        """
    @property
    def rejection(self) -> str:
        """
        step 1's rule that rejected it ("none" when it passed)
        """
    @property
    def rho(self) -> typing.Any:
        """
        ρ_C, the largest joint torque it needs over every vertex (None when infeasible)
        """
    @property
    def torques(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        τ at the worst vertex, every joint in finger order (canonical: least Σ|τ|)
        """
    @property
    def values(self) -> list[float]:
        """
        φ of every [pose][RAS vertex][REFS vertex], flattened (NaN: infeasible).
        """
    @property
    def worst(self) -> tuple[int, int, int]:
        """
        (pose, acceleration vertex, wrench vertex) attaining ρ_C
        """
class SearchResult:
    """
    The answer to eq. (13).
    """
    @property
    def base_best(self) -> typing.Any:
        """
        With per_base=True: per base of the search space, the least rho_C of its candidates (NaN: none); else None.
        """
    @property
    def lower_bound(self) -> typing.Any:
        """
        A proven lower bound on the optimum rho (rho itself when optimal; None when stopped before every candidate had one, or infeasible).
        """
    @property
    def optimum(self) -> Evaluation:
        """
        the optimum's Evaluation (None when none)
        """
    @property
    def optimum_index(self) -> int:
        """
        the optimum's candidate index (-1: none)
        """
    @property
    def reason(self) -> str:
        """
        why not optimal ("" when optimal)
        """
    @property
    def rho(self) -> typing.Any:
        """
        ρ of the optimum (None when none was solved)
        """
    @property
    def stats(self) -> dict:
        """
        counts and times (dict): candidates, feasible, rejected, LPs, seconds
        """
    @property
    def status(self) -> str:
        """
        "optimal", "infeasible", "stopped" (the time limit) or "interrupted" (the progress callback or Ctrl-C).
        """
    @property
    def top(self) -> list[Evaluation]:
        """
        The `top` best candidates, best first, each evaluated.
        """
    @property
    def top_index(self) -> list[int]:
        """
        the k best candidates' indices, best first (top=k)
        """
    @property
    def values(self) -> typing.Any:
        """
        With keep_values=True: every feasible candidate (dict of index, value, kind: "exact" (value is rho_C), "lower_bound" (rho_C >= value), "infeasible", "unknown"); else None.
        """
class BracketResult:
    """
    A spatial scenario solved with the inscribed and the circumscribed m-sided pyramid: upper = ρ_in ≥ ρ_exact ≥ lower = ρ_out.
    """
    @property
    def circumscribed(self) -> SearchResult:
        """
        The search with circumscribed pyramids.
        """
    @property
    def inscribed(self) -> SearchResult:
        """
        The search with inscribed pyramids (safe for the real cone).
        """
    @property
    def lower(self) -> typing.Any:
        """
        ρ under the circumscribed pyramid (≤ ρ_exact)
        """
    @property
    def upper(self) -> typing.Any:
        """
        ρ under the inscribed pyramid (≥ ρ_exact)
        """
    @property
    def width(self) -> typing.Any:
        """
        upper − lower
        """
class IkSolver:
    """
    Members:
    
      SLSQP
    
      LMA
    """
    LMA: typing.ClassVar[IkSolver]
    SLSQP: typing.ClassVar[IkSolver]
    __members__: typing.ClassVar[dict[str, IkSolver]]
    @typing.overload
    def __eq__(self, other: IkSolver) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: IkSolver) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class IkOptions:
    solver: IkSolver
    def __init__(self, solver: IkSolver = IkSolver.SLSQP, starts: typing.SupportsInt | typing.SupportsIndex = 8, more_starts: typing.SupportsInt | typing.SupportsIndex = 56, tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-10, max_evaluations: typing.SupportsInt | typing.SupportsIndex = 400) -> None:
        ...
    @property
    def max_evaluations(self) -> int:
        ...
    @max_evaluations.setter
    def max_evaluations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def more_starts(self) -> int:
        ...
    @more_starts.setter
    def more_starts(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def starts(self) -> int:
        ...
    @starts.setter
    def starts(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tolerance(self) -> float:
        ...
    @tolerance.setter
    def tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class GeneralIkResult:
    def __bool__(self) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def error(self) -> float:
        ...
    @property
    def q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def reason(self) -> str:
        ...
    @property
    def start(self) -> int:
        ...
    @property
    def status(self) -> IkStatus:
        ...
class GeneralIk:
    """
    Inverse kinematics of any finger (solver made once).
    """
    def __init__(self, finger: Finger, options: IkOptions = ...) -> None:
        ...
    def solve(self, base_pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"], point_in_tip_link: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], target: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], q_rest: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None) -> GeneralIkResult:
        ...
    @property
    def redundancy(self) -> int:
        ...
class ConvexPolyhedron:
    """
    A convex polyhedron: hull vertices and faces (outward normals).
    """
    @property
    def faces(self) -> list[list[int]]:
        """
        Vertex indices of each face, counter-clockwise seen from outside.
        """
    @property
    def normals(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        Unit outward normal of each face.
        """
    @property
    def offsets(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        normal · x = offset on each face.
        """
    @property
    def vertices(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        ...
class MassProperties:
    """
    Volume, mass, centre of mass and inertia about it (uniform density).
    """
    def with_mass(self, mass: typing.SupportsFloat | typing.SupportsIndex) -> MassProperties:
        """
        The same solid at a total mass.
        """
    @property
    def centroid(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def inertia(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def mass(self) -> float:
        ...
    @property
    def volume(self) -> float:
        ...
class Shape:
    """
    One collision solid at a pose in its carrier's frame (FCL).
    """
    class Kind:
        """
        Members:
        
          BOX
        
          SPHERE
        
          CYLINDER
        
          CAPSULE
        
          MESH
        
          FCL
        """
        BOX: typing.ClassVar[Shape.Kind]
        CAPSULE: typing.ClassVar[Shape.Kind]
        CYLINDER: typing.ClassVar[Shape.Kind]
        FCL: typing.ClassVar[Shape.Kind]
        MESH: typing.ClassVar[Shape.Kind]
        SPHERE: typing.ClassVar[Shape.Kind]
        __members__: typing.ClassVar[dict[str, Shape.Kind]]
        @typing.overload
        def __eq__(self, other: Shape.Kind) -> bool:
            ...
        @typing.overload
        def __eq__(self, other: typing.Any) -> bool:
            ...
        def __getstate__(self) -> int:
            ...
        def __hash__(self) -> int:
            ...
        def __index__(self) -> int:
            ...
        def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
            ...
        def __int__(self) -> int:
            ...
        @typing.overload
        def __ne__(self, other: Shape.Kind) -> bool:
            ...
        @typing.overload
        def __ne__(self, other: typing.Any) -> bool:
            ...
        def __repr__(self) -> str:
            ...
        def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
            ...
        def __str__(self) -> str:
            ...
        @property
        def name(self) -> str:
            ...
        @property
        def value(self) -> int:
            ...
    @staticmethod
    def box(sides: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> Shape:
        """
        Side lengths along x, y, z, centred.
        """
    @staticmethod
    def capsule(radius: typing.SupportsFloat | typing.SupportsIndex, length: typing.SupportsFloat | typing.SupportsIndex, pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> Shape:
        """
        Axis z, centred; length between the end centres.
        """
    @staticmethod
    def cylinder(radius: typing.SupportsFloat | typing.SupportsIndex, length: typing.SupportsFloat | typing.SupportsIndex, pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> Shape:
        """
        Axis z, centred.
        """
    @staticmethod
    def mesh(vertices: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], triangles: typing.Annotated[numpy.typing.ArrayLike, numpy.int32, "[m, n]"], pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> Shape:
        """
        A triangle surface.
        """
    @staticmethod
    def sphere(radius: typing.SupportsFloat | typing.SupportsIndex, pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> Shape:
        ...
    def __repr__(self) -> str:
        ...
    def signed_distance(self, point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> float:
        """
        From a point in the carrier's frame: < 0 inside (minus the depth), > 0 outside.
        """
    @property
    def collision_index(self) -> int:
        """
        Its <collision> element's index among its URDF link's (0-based), or -1.
        """
    @property
    def collision_name(self) -> str:
        """
        Its <collision> element's name attribute ('' when none).
        """
    @property
    def kind(self) -> Shape.Kind:
        ...
    @property
    def link(self) -> str:
        """
        The URDF link it was read from ('' when not from a URDF).
        """
    @property
    def pose(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
    @property
    def triangles(self) -> typing.Any:
        """
        A mesh's (vertices n x 3, triangles k x 3) in its own frame (its pose not applied); None for other kinds.
        """
class Clearance:
    """
    How far apart two things are (m); 0 and colliding when they overlap.
    """
    def __repr__(self) -> str:
        ...
    @property
    def colliding(self) -> bool:
        ...
    @property
    def distance(self) -> float:
        ...
    @property
    def first(self) -> str:
        ...
    @property
    def second(self) -> str:
        ...
class HandModel:
    """
    A URDF hand: fingers, their contacts and rest postures, collision geometry.
    """
    def __len__(self) -> int:
        ...
    def contact_centre(self, finger: typing.SupportsInt | typing.SupportsIndex, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def contact_jacobian(self, finger: typing.SupportsInt | typing.SupportsIndex, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        3 x joints, of the contact centre.
        """
    def contact_point(self, finger: typing.SupportsInt | typing.SupportsIndex, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], inward_normal: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        centre + r n: where the sphere touches a surface of inward normal n.
        """
    def contact_shape(self, finger: typing.SupportsInt | typing.SupportsIndex) -> int:
        """
        The contact's shape: an index into link_shapes(finger)[-1] (the last link's), or -1 when it has none.
        """
    def finger_finger(self, q: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> Clearance:
        """
        Nearest pair of links of two fingers, or of one finger two or more joints apart.
        """
    def finger_object(self, finger: typing.SupportsInt | typing.SupportsIndex, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], object: typing.Any, object_pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ..., base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> list[Clearance]:
        """
        Per link of the finger: its clearance from the object (a Shape or a list).
        """
    def finger_object_except_contact(self, finger: typing.SupportsInt | typing.SupportsIndex, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], object: typing.Any, object_pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ..., base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> list[Clearance]:
        """
        As finger_object, the contact's shape (contact_shape) left out of the last link's: step 1's rule.
        """
    def finger_palm(self, q: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> Clearance:
        """
        The palm against every finger link but the first.
        """
    def gravity_torques(self, finger: typing.SupportsInt | typing.SupportsIndex, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gravity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        g_r(q, g).
        """
    def inverse_kinematics(self, finger: typing.SupportsInt | typing.SupportsIndex, target: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], inward_normal: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> GeneralIkResult:
        """
        Joint angles putting the contact on target (sphere centre at target - r n), nearest the rest posture.
        """
    def joint_inertia(self, finger: typing.SupportsInt | typing.SupportsIndex, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        M_r(q).
        """
    def joint_points(self, finger: typing.SupportsInt | typing.SupportsIndex, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Joint origins and the tip link's origin ((segments + 1) x 3).
        """
    def link_frames(self, finger: typing.SupportsInt | typing.SupportsIndex, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]]:
        """
        Link k's frame (4×4, world) for each joint k at angles q and palm pose base, then the tip link's.
        """
    def link_shapes(self, finger: typing.SupportsInt | typing.SupportsIndex) -> list[list[Shape]]:
        """
        Per link of the finger (link k moves with joint k): its collision shapes, in its frame.
        """
    def pair_disabled(self, link1: str, link2: str) -> bool:
        """
        Did the SRDF disable this pair of URDF links?
        """
    def palm_object(self, object: typing.Any, object_pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ..., base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> Clearance:
        ...
    def point_jacobian(self, finger: typing.SupportsInt | typing.SupportsIndex, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], link: typing.SupportsInt | typing.SupportsIndex, point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    def tip_frame(self, finger: typing.SupportsInt | typing.SupportsIndex, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        The tip link's frame (4 x 4).
        """
    @property
    def contacts(self) -> list:
        ...
    @property
    def couplings(self) -> list:
        """
        The <mimic>s across fingers: each a dict of follower_finger, follower_joint, leader_finger, leader_joint (indices, from 0; joints among the finger's variables), multiplier and offset: q_follower = multiplier * q_leader + offset.
        """
    @property
    def disabled_pairs(self) -> int:
        """
        How many link pairs the SRDF disabled (0 without one).
        """
    @property
    def fingers(self) -> list[Finger]:
        ...
    @property
    def palm(self) -> str:
        ...
    @property
    def palm_shapes(self) -> list[Shape]:
        """
        The palm's collision shapes, in the palm frame.
        """
    @property
    def tips(self) -> list[str]:
        ...
    @property
    def urdf(self) -> str:
        ...
class ContinuousGrasp:
    """
    A grasp off the grid: a base and one contact point per finger.
    """
    @property
    def arc(self) -> list[float]:
        """
        planar, per finger: distance along that side from its first vertex (m)
        """
    @property
    def base(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def contacts(self) -> list[CandidatePoint]:
        """
        per finger: CandidatePoint (object frame)
        """
    @property
    def rotation(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        the palm's orientation (spatial; identity planar)
        """
    @property
    def sides(self) -> list[int]:
        """
        per finger: the polygon side (vertex k to k+1); spatial: the first surface triangle of its face
        """
class RefineResult:
    """
    What a continuous refinement found (grid optimum kept when not refined).
    """
    def __repr__(self) -> str:
        ...
    @property
    def algorithm(self) -> str:
        ...
    @property
    def evaluation(self) -> Evaluation:
        ...
    @property
    def evaluations(self) -> int:
        ...
    @property
    def fixed(self) -> list[str]:
        """
        parameters held at the grid value (no feasible neighbour)
        """
    @property
    def grasp(self) -> ContinuousGrasp:
        ...
    @property
    def grid(self) -> ContinuousGrasp:
        ...
    @property
    def grid_rho(self) -> float:
        ...
    @property
    def improvement(self) -> float:
        ...
    @property
    def infeasible_evaluations(self) -> int:
        ...
    @property
    def infeasible_reasons(self) -> list[str]:
        ...
    @property
    def reason(self) -> str:
        ...
    @property
    def refined(self) -> bool:
        ...
    @property
    def rho(self) -> float:
        ...
    @property
    def seconds(self) -> float:
        ...
    @property
    def stop_reason(self) -> str:
        ...
    @property
    def verified(self) -> bool:
        ...
class RefineProblem:
    """
    The continuous problem around a feasible grid grasp.
    """
    def __init__(self, scenario: Scenario, grid: Evaluation, algorithm: str = 'slsqp', base_box: typing.SupportsFloat | typing.SupportsIndex = -1.0, side_margin: typing.SupportsFloat | typing.SupportsIndex = 0.001, rotation_box: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def candidate_at(self, theta: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> Candidate:
        ...
    def fix(self, k: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        hold parameter k at its start value
        """
    def grasp_at(self, theta: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> ContinuousGrasp:
        ...
    def scenario_at(self, theta: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> Scenario:
        ...
    def value(self, theta: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gradient: bool = False) -> dict:
        """
        V_v(θ) of every vertex (and their gradients, vertices × parameters) as a dict.
        """
    @property
    def linear_constraints(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
        """
        (C, d): C theta <= d keeps spatial contacts inside their faces
        """
    @property
    def lower(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def names(self) -> list[str]:
        ...
    @property
    def start(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def upper(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
def _build_scenario(description: typing.Any, source: str = '<description>', default_name: str = 'scenario', base_dir: str = '') -> dict:
    ...
def _load_scenario_file(path: str) -> dict:
    """
    Read a scenario file: a dict of the scenario and what the file says beyond it.
    """
def _parse_scenario(text: str, source: str = '<string>', default_name: str = 'scenario', base_dir: str = '') -> dict:
    ...
def _time_finger_object(hand: HandModel, finger: typing.SupportsInt | typing.SupportsIndex, qs: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]], object: typing.Any, object_pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> tuple[float, float]:
    ...
def _time_fk_jacobian(finger: Finger, qs: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]]) -> tuple[float, float]:
    ...
def assemble_grasp(space: Space, fingers: collections.abc.Sequence[FingerState], object: Object, object_pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"]) -> GraspInstance:
    ...
def axis_rotation_accelerations(poses: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"]], axis: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], angular_accelerations: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> list[list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]]:
    """
    6-D RAS vertices (α u × (c − p), α u) per pose.
    """
def axis_rotation_workspace(axis: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], angles: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]]:
    """
    4x4 poses turned about an axis through a point.
    """
def ball_in_hull_radius(wrenches: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], max_subsets: typing.SupportsFloat | typing.SupportsIndex = 5000000.0) -> float:
    """
    The radius of the largest origin-centred ball inside the convex hull of the columns (D × K); 0 when the origin is not strictly inside. Exact, by every facet of the hull.
    """
def box_face_candidates(half_extents: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], per_side: typing.SupportsInt | typing.SupportsIndex) -> list[CandidatePoint]:
    """
    n × n points per face at the midpoints of equal parts, inward normals.
    """
def box_mass_properties(half_extents: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], density: typing.SupportsFloat | typing.SupportsIndex) -> MassProperties:
    ...
def box_mesh(half_extents: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> tuple:
    """
    (vertices, triangles) of a centred box.
    """
def box_polyhedron(half_extents: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> ConvexPolyhedron:
    """
    A centred box as a convex polyhedron (faces +x, −x, +y, −y, +z, −z).
    """
def check_closed_mesh(vertices: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"], triangles: typing.Annotated[numpy.typing.ArrayLike, numpy.int32, "[m, 3]"]) -> None:
    """
    Raise ValueError unless the mesh is closed, manifold, consistently oriented and outward facing.
    """
def contact_jacobian(space: Space, fingers: collections.abc.Sequence[Finger], q: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]], contacts: collections.abc.Sequence[Contact], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    J of eq. (2) (L d × M), block diagonal over fingers.
    """
def convex_hull(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"]) -> ConvexPolyhedron:
    """
    The convex hull of N×3 points (at least 4, not coplanar).
    """
def cylinder_candidates(radius: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, around: typing.SupportsInt | typing.SupportsIndex, along: typing.SupportsInt | typing.SupportsIndex, cap_spacing: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> list[CandidatePoint]:
    """
    Side points (around × along), then cap lattices (top, bottom), inward normals.
    """
def cylinder_mass_properties(radius: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, density: typing.SupportsFloat | typing.SupportsIndex) -> MassProperties:
    ...
def cylinder_mesh(radius: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, sides: typing.SupportsInt | typing.SupportsIndex) -> tuple:
    """
    (vertices, triangles) of a centred z-axis cylinder as a prism on its inscribed regular polygon.
    """
def diagnose(scenario: Scenario, examples: typing.SupportsInt | typing.SupportsIndex = 3, count_candidates: bool = True) -> dict:
    """
    Step 1 counted rule by rule: why candidates fail. tracks[rule][finger][pose + 1] counts finger tracks (base clear of the object x candidate point) first failing that rule at that pose (column 0: B_r; tracks['none'][finger][0]: feasible tracks); candidates[rule]: candidates first failing it; examples: a few failures per rule (finger -1: the base's or the pair's rule; pose -1: B_r).
    """
def epsilon_quality(space: Space, contacts: collections.abc.Sequence[Contact], reference: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], torque_scale: typing.SupportsFloat | typing.SupportsIndex, sides: typing.SupportsInt | typing.SupportsIndex = 8) -> float:
    """
    Ferrari–Canny ε, L1 metric (GraspIt!'s "epsilon"); for reference only: the search optimises ρ.
    """
def evaluate(scenario: Scenario, candidate: Candidate, threads: typing.Any = 1) -> Evaluation:
    """
    Step 1 and Subproblem 1 of one candidate (its poses swept on `threads` threads, 0: every core).
    """
def face_lattice_candidates(polyhedron: ConvexPolyhedron, spacing: typing.SupportsFloat | typing.SupportsIndex) -> list[CandidatePoint]:
    """
    A square lattice of the spacing on each face, spacing/2 inside its edges, inward normals.
    """
def finger_state(space: Space, finger: Finger, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], contacts: collections.abc.Sequence[Contact], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> FingerState:
    ...
def friction_cone_generators(space: Space, normal: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], friction: typing.SupportsFloat | typing.SupportsIndex, sides: typing.SupportsInt | typing.SupportsIndex = 8, approximation: ConeApproximation = ConeApproximation.INSCRIBED) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    Cone generators E (d × m): f = E λ, λ ≥ 0.
    """
def grasp_matrix(space: Space, contacts: collections.abc.Sequence[Contact], object_origin: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    G (D × L d).
    """
def gravity_cap_wrenches(mass: typing.SupportsFloat | typing.SupportsIndex, gravity: typing.SupportsFloat | typing.SupportsIndex, up: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], cap_angle: typing.SupportsFloat | typing.SupportsIndex, count: typing.SupportsInt | typing.SupportsIndex) -> list[WrenchVertex]:
    """
    REFS vertices (m g u, 0) with gravity −g u for u on the cap about `up`.
    """
def half_circle_wrenches(radius: typing.SupportsFloat | typing.SupportsIndex, count: typing.SupportsInt | typing.SupportsIndex, mass: typing.SupportsFloat | typing.SupportsIndex, gravity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None) -> list[WrenchVertex]:
    """
    REFS vertices on the upward half circle, gravity -w/m by default.
    """
def inverse_kinematics(finger: Finger, base_pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"], point_in_tip_link: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], target: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], q_rest: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None, options: IkOptions = ...) -> GeneralIkResult:
    """
    Joint angles within limits putting a point fixed in the tip link at target (hand frame).
    """
def inverse_kinematics_planar(finger: Finger, target: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], base: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"] = ...) -> IkResult:
    """
    Joint angles putting a planar two-link fingertip at target, within the limits.
    """
def load_hand(urdf: str, *, palm: str, fingers: collections.abc.Sequence, srdf: str | None = None) -> HandModel:
    """
    A URDF hand: fingers=[{"tip": link, "contact": {"centre": [x, y, z], "radius": r, "shape": k or name}, "rest": [...]}, ...].
    """
def load_mesh(path: str, scale: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"] = ...) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, n]"]]:
    """
    Every mesh of a file (assimp) merged: (vertices N x 3, triangles M x 3).
    """
def load_urdf_fingers(path: str, palm: str, tips: collections.abc.Sequence[str]) -> list[Finger]:
    """
    Fingers from a URDF file: one per tip link, each the chain from the palm link to it.
    """
def lp_solve(c: typing.Any, A_eq: typing.Any = None, b_eq: typing.Any = None, A_ub: typing.Any = None, b_ub: typing.Any = None, lower: typing.Any = None, upper: typing.Any = None, cutoff: typing.SupportsFloat | typing.SupportsIndex = ..., max_iterations: typing.SupportsInt | typing.SupportsIndex = 5000) -> dict:
    """
    Solve an LP with graspopt's dense simplex (cold start).
    
    min c.x  s.t.  A_eq x = b_eq,  A_ub x <= b_ub,  lower <= x <= upper.
    
    A_eq/A_ub: 2-D arrays with len(c) columns, or None for no rows.
    lower/upper: arrays, scalars, or None (lower None = 0, upper None = +inf, as in
    scipy.optimize.linprog); -inf/+inf bounds are allowed.
    cutoff: stop with status "cutoff" once the optimum is proved to exceed it; then
    "objective" is the proven lower bound.
    Returns a dict: status ("optimal", "infeasible", "unbounded", "cutoff",
    "iteration_limit", "numerical_failure"), objective, x (empty unless optimal),
    iterations (simplex pivots), warm_started.  Bad sizes or NaN raise ValueError.
    """
def max_radius(vertices: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]], reference: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> float:
    """
    The distance from `reference` to the farthest vertex.
    """
def mesh_mass_properties(vertices: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"], triangles: typing.Annotated[numpy.typing.ArrayLike, numpy.int32, "[m, 3]"], density: typing.SupportsFloat | typing.SupportsIndex) -> MassProperties:
    """
    Mass properties of the solid a closed mesh bounds (divergence theorem).
    """
def mesh_surface_candidates(vertices: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"], triangles: typing.Annotated[numpy.typing.ArrayLike, numpy.int32, "[m, 3]"], spacing: typing.SupportsFloat | typing.SupportsIndex) -> list[CandidatePoint]:
    """
    Per-triangle barycentric lattice points at the spacing, inward normals.
    """
def per_edge_candidates(vertices: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], per_edge: typing.SupportsInt | typing.SupportsIndex) -> list[CandidatePoint]:
    """
    n candidate points on every edge of a polygon, inward normals.
    """
def planar_pose(x: typing.SupportsFloat | typing.SupportsIndex, y: typing.SupportsFloat | typing.SupportsIndex, theta: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
    """
    The 4x4 pose of a planar placement (x, y, θ).
    """
def planar_rotation_about(point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], theta: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
    """
    The 4x4 pose of the object turned by θ about a point (hand frame).
    """
def point_dim(arg0: Space) -> int:
    """
    d: 2 planar, 3 spatial
    """
def polygon_inertia(vertices: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], mass: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    A uniform lamina's inertia tensor about the object frame's origin.
    """
def polyhedron_mass_properties(polyhedron: ConvexPolyhedron, density: typing.SupportsFloat | typing.SupportsIndex) -> MassProperties:
    ...
def polyhedron_mesh(polyhedron: ConvexPolyhedron) -> tuple:
    """
    (vertices, triangles): the faces fanned into triangles.
    """
def primitive_wrenches(space: Space, contacts: collections.abc.Sequence[Contact], reference: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], torque_scale: typing.SupportsFloat | typing.SupportsIndex, sides: typing.SupportsInt | typing.SupportsIndex = 8) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    The cone edges of every contact with unit normal force, as wrenches about `reference` with the torque rows divided by `torque_scale` (D × K).
    """
def range_values(min: typing.SupportsFloat | typing.SupportsIndex, max: typing.SupportsFloat | typing.SupportsIndex, step: typing.SupportsFloat | typing.SupportsIndex) -> list[float]:
    """
    min, min + step, ..., max, each rounded to 12 decimals.
    """
def rectangle_object(width: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, mass: typing.SupportsFloat | typing.SupportsIndex, friction: typing.SupportsFloat | typing.SupportsIndex, candidates: collections.abc.Sequence[CandidatePoint] = []) -> Object:
    """
    A uniform rectangle centred on the object frame.
    """
@typing.overload
def refine(scenario: Scenario, result: SearchResult, algorithm: str = 'slsqp', base_box: typing.SupportsFloat | typing.SupportsIndex = -1.0, max_evaluations: typing.SupportsInt | typing.SupportsIndex = 200, side_margin: typing.SupportsFloat | typing.SupportsIndex = 0.001, rotation_box: typing.SupportsFloat | typing.SupportsIndex = 0.0, keep_going: collections.abc.Callable | None = None) -> RefineResult:
    """
    Refine a feasible grid grasp (a SearchResult's optimum or an Evaluation) continuously: base within
    base_box (negative: one grid step), the palm's rotation vector within rotation_box (spatial; 0: held)
    and each contact along its side (spatial: in its face), contact structure fixed. The
    answer's rho is evaluate()'s, never the optimiser's; when not refined the grid grasp stands.
    keep_going: called before each evaluation; False (or Ctrl-C) stops at once, the grid grasp standing.
    """
@typing.overload
def refine(scenario: Scenario, result: Evaluation, algorithm: str = 'slsqp', base_box: typing.SupportsFloat | typing.SupportsIndex = -1.0, max_evaluations: typing.SupportsInt | typing.SupportsIndex = 200, side_margin: typing.SupportsFloat | typing.SupportsIndex = 0.001, rotation_box: typing.SupportsFloat | typing.SupportsIndex = 0.0, keep_going: collections.abc.Callable | None = None) -> RefineResult:
    """
    Refine a feasible grid grasp (a SearchResult's optimum or an Evaluation) continuously: base within
    base_box (negative: one grid step), the palm's rotation vector within rotation_box (spatial; 0: held)
    and each contact along its side (spatial: in its face), contact structure fixed. The
    answer's rho is evaluate()'s, never the optimiser's; when not refined the grid grasp stands.
    keep_going: called before each evaluation; False (or Ctrl-C) stops at once, the grid grasp standing.
    """
def rod_link(length: typing.SupportsFloat | typing.SupportsIndex, mass: typing.SupportsFloat | typing.SupportsIndex, lower: typing.SupportsFloat | typing.SupportsIndex, upper: typing.SupportsFloat | typing.SupportsIndex) -> Link:
    """
    A uniform thin rod along the link's x axis, rotating about z.
    """
def rotation_accelerations(poses: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"]], about: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], angular_accelerations: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> list[list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]]:
    """
    RAS vertices of rotations about a fixed point, per pose.
    """
def rotation_workspace(about: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], angles: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]]:
    """
    The object rotated about a fixed point by each angle (4x4 poses).
    """
def round_decimals(x: typing.SupportsFloat | typing.SupportsIndex, decimals: typing.SupportsInt | typing.SupportsIndex = 12) -> float:
    """
    Python's round(x, decimals), as the core rounds generated coordinates.
    """
def shape_clearance(a: Shape, frame_a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"], b: Shape, frame_b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"]) -> Clearance:
    ...
def side_candidates(width: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, vertical: typing.SupportsInt | typing.SupportsIndex = 0, horizontal: typing.SupportsInt | typing.SupportsIndex = 0) -> list[CandidatePoint]:
    """
    Candidate points on a rectangle's vertical, then horizontal sides.
    """
def solve(scenario: Scenario, threads: typing.Any = 0, exhaustive: bool = False, epsilon: typing.SupportsFloat | typing.SupportsIndex = 1e-09, subsample: typing.SupportsInt | typing.SupportsIndex = 0, seed: typing.SupportsInt | typing.SupportsIndex = 0, progress: collections.abc.Callable | None = None, top: typing.SupportsInt | typing.SupportsIndex = 1, keep_values: bool = False, per_base: bool = False, time_limit: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> SearchResult:
    """
    Solve eq. (13): the branch and bound (or exhaustive search) over the candidates. time_limit > 0: stop after that many seconds (status "stopped": rho and optimum the best found so far, lower_bound proven).
    """
def solve_bracket(scenario: Scenario, threads: typing.Any = 1, exhaustive: bool = False, epsilon: typing.SupportsFloat | typing.SupportsIndex = 1e-09, time_limit: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> BracketResult:
    """
    Solve a spatial scenario twice, with inscribed and circumscribed pyramids (C++ solve_bracket): ρ_in ≥ ρ_exact ≥ ρ_out. ValueError for a planar scenario (its cones are exact).
    """
def solve_vertex(instance: GraspInstance, acceleration: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], wrench: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gravity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], cones: ConeModel = ..., cutoff: typing.SupportsFloat | typing.SupportsIndex = ...) -> VertexResult:
    """
    Subproblem 2 of one grasp instance at one vertex (cold).
    """
def spaced_base(fingers: typing.SupportsInt | typing.SupportsIndex, spacing: typing.SupportsFloat | typing.SupportsIndex) -> tuple[list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]], tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]]:
    """
    Mounts of first joints spacing apart on the base, and the base segment.
    """
def spherical_cap_directions(centre: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], cap_angle: typing.SupportsFloat | typing.SupportsIndex, count: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
    """
    count×3 unit directions: a Fibonacci spiral on the cap.
    """
def translation_grid_workspace(x: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], y: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], z: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], rotation: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"] = ...) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]]:
    """
    4x4 poses translated by every (x, y, z), x outer, z inner.
    """
def translation_workspace(x: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], y: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], theta: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]]:
    """
    The object translated by every (dx, dy), dx outer (4x4 poses).
    """
def urdf_fingers_from_string(xml: str, palm: str, tips: collections.abc.Sequence[str]) -> list[Finger]:
    """
    The same from URDF text.
    """
def with_palm_accelerations(wrenches: collections.abc.Sequence[collections.abc.Sequence[WrenchVertex]], accelerations: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]], mass: typing.SupportsFloat | typing.SupportsIndex, wrench_dim: typing.SupportsInt | typing.SupportsIndex) -> list[list[WrenchVertex]]:
    """
    The REFS (per pose) with every palm acceleration a_h (hand frame, m/s^2): each vertex (w, g) becomes
    (w + m (a_h, 0), g - a_h), vertex xi |H| + h: the arm's acceleration of the hand as a fictitious gravity.
    """
def wrench_dim(arg0: Space) -> int:
    """
    D: 3 planar, 6 spatial
    """
JOINT_LIMIT_TOLERANCE: float = 1e-09
__version__: str = '0.1.0'
