"""
directik compiled core: robot, kinematics, direct-search IK, dynamics and rate-level solutions.
"""
from __future__ import annotations
import collections.abc
import enum
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Box', 'Capsule', 'Cylinder', 'DHConvention', 'DHRow', 'Decision', 'ErrorFunction', 'HalfSpace', 'Inertia', 'InvalidArgumentError', 'JointScaling', 'JointType', 'Link', 'MissingDataError', 'ModelFile', 'ModelWarning', 'Objective', 'Pattern', 'RATE_RANK_TOLERANCE', 'ROTATION_TOLERANCE', 'Robot', 'Scene', 'SearchStep', 'SingularJacobianError', 'SolveResult', 'Solver', 'SolverOptions', 'Sphere', 'Status', 'Strategy', 'Task', 'bounding_shape', 'checked_pose', 'inertias_to_link_frames', 'links_from_dh', 'min_joint_acceleration', 'min_joint_speed', 'min_joint_torque', 'min_kinetic_energy', 'nearest_rotation', 'orthonormalize', 'read_model_file', 'shape_distance', 'solve_all_classes', 'solve_batch', 'solve_path']
class InvalidArgumentError(ValueError):
    pass
class MissingDataError(RuntimeError):
    pass
class SingularJacobianError(ArithmeticError):
    pass
class JointType(enum.Enum):
    """
    Joint motion about/along the link's local z axis.
    
    Members
    -------
    Revolute
        rotation about z by q (rad)
    Prismatic
        translation along z by q (m)
    """
    Prismatic: typing.ClassVar[JointType]
    Revolute: typing.ClassVar[JointType]
    @classmethod
    def __new__(cls, value):
        ...
class DHConvention(enum.Enum):
    """
    Denavit-Hartenberg convention of a table.
    
    Members
    -------
    Modified
        Craig's proximal DH: row i = a_{i-1}, alpha_{i-1}, d_i, offset_i
    Standard
        distal DH: row i = a_i, alpha_i, d_i, offset_i
    """
    Modified: typing.ClassVar[DHConvention]
    Standard: typing.ClassVar[DHConvention]
    @classmethod
    def __new__(cls, value):
        ...
class Link:
    """
    One link: a fixed rigid transform followed by one joint motion about/along local z.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    def __getstate__(self) -> tuple:
        ...
    def __init__(self, fixed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], type: JointType = JointType.Revolute, joint_name: str = '') -> None:
        """
        Parameters
        ----------
        fixed : (4, 4) array
            Rigid transform from the previous link frame.
        type : JointType
            Joint motion after the fixed transform.
        joint_name : str
            Optional name.
        """
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    @property
    def fixed(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        (4, 4) fixed transform.
        """
    @property
    def joint_name(self) -> str:
        """
        Joint name.
        """
    @property
    def type(self) -> JointType:
        """
        Joint type.
        """
class Inertia:
    """
    Rigid-body inertia of one link in its own frame.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    def __getstate__(self) -> tuple:
        ...
    def __init__(self, mass: typing.SupportsFloat | typing.SupportsIndex, com: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], inertia_com: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        """
        Parameters
        ----------
        mass : float
            kg.
        com : (3,) array
            Centre of mass in the link frame (m).
        inertia_com : (3, 3) array
            Inertia about the COM, link-frame axes (kg m^2).
        """
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    @property
    def com(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def inertia_com(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def mass(self) -> float:
        ...
class DHRow:
    """
    One Denavit-Hartenberg row (meaning depends on the DHConvention).
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    def __getstate__(self) -> tuple[float, float, float, float, JointType]:
        ...
    def __init__(self, a: typing.SupportsFloat | typing.SupportsIndex, alpha: typing.SupportsFloat | typing.SupportsIndex, d: typing.SupportsFloat | typing.SupportsIndex, theta_offset: typing.SupportsFloat | typing.SupportsIndex, type: JointType = JointType.Revolute) -> None:
        ...
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    @property
    def a(self) -> float:
        ...
    @property
    def alpha(self) -> float:
        ...
    @property
    def d(self) -> float:
        ...
    @property
    def theta_offset(self) -> float:
        ...
    @property
    def type(self) -> JointType:
        ...
class Robot:
    """
    Immutable serial-chain robot (shareable across threads).
    
    Flange pose = base * prod_i(links[i].fixed * Motion_i(q_i)) * tool.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    @staticmethod
    def from_file(path: str) -> Robot:
        """
        The Robot a model file describes.
        
        Raises
        ------
        InvalidArgumentError
            Unreadable file, malformed JSON, a schema violation or an invalid robot.
        """
    @staticmethod
    def from_urdf(path_or_xml: str, base_link: str | None = None, tip_link: str | None = None, srdf: str | None = None) -> Robot:
        """
        The serial chain base_link -> tip_link of a URDF (a file path, or the XML text itself). base_link defaults to the root link, tip_link to the one leaf below the base (an error lists the roots and leaves when that is ambiguous).
        
        Collision geometry from <collision> (STL meshes as bounding shapes), srdf (a path or the XML text) for
        the disabled pairs (Robot.from_urdf documents the rules).
        
        <mimic> joints couple: a mimic joint moves by multiplier * q_master + offset, and the master is the robot's coordinate (on the chain or not; see Robot::from_urdf).
        
        Warns (ModelWarning) for joints with lower == upper, coupled coordinates held at one value by their joints' limits, link inertias unusable for dynamics and STL meshes replaced by bounding shapes.
        
        Raises
        ------
        InvalidArgumentError
            Malformed or unsafe XML (entity declarations, external DTD), xacro input, a missing link, no serial chain, an unsupported joint, a <mimic> joint whose master is missing, itself a mimic or followed with multiplier 0, a malformed number.
        """
    def __getstate__(self) -> tuple[int, tuple, tuple, dict, typing.Any]:
        ...
    @typing.overload
    def __init__(self, links: collections.abc.Sequence[Link], lower: typing.Any = None, upper: typing.Any = None, base: typing.Any = None, tool: typing.Any = None, gravity: typing.Any = None, inertias: collections.abc.Sequence[Inertia] | None = None, name: str = 'robot', couplings: collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex]] | None = None, joint_names: collections.abc.Sequence[str] | None = None) -> None:
        """
        Parameters
        ----------
        links : list[Link]
            The chain, at least one link.
        lower, upper : (n,) arrays or None
            Joint limits (rad or m); None or +-inf means unlimited.
        base, tool : (4, 4) arrays or None
            world_T_frame0 and frame_n_T_flange.
        gravity : (3,) array or None
            m/s^2 in the world frame, default (0, 0, -9.81).
        inertias : list[Inertia] or None
            One per link, in the link frames.
        name : str
        couplings : list[tuple[int, float, float]] or None
            Coupled (mimic) joints: per link, (coordinate, multiplier, offset):
            link i moves by multiplier * q[coordinate] + offset. None: each link its own coordinate.
        joint_names : list[str] or None
            With couplings: one name per coordinate (default: the joint name of its first link).
            lower and upper are then per coordinate.
        
        Raises
        ------
        InvalidArgumentError
            Empty chain, size mismatch, NaN, lower > upper, non-rigid transform, a coupling
            with a zero or non-finite multiplier, a coordinate out of range or driving no link.
        
        Warns
        -----
        ModelWarning
            Link inertias unusable for dynamics (the robot still serves kinematics and IK).
        """
    @typing.overload
    def __init__(self, robot: Robot) -> None:
        """
        A copy of a robot (Robot(robot) wraps what the loaders return).
        """
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    def bias(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[n]"]:
        """
        Bias torque C(q, qd) qd: Coriolis and centripetal terms, no gravity.
        
        Parameters
        ----------
        q, qd : (n,) arrays
        
        Returns
        -------
        (n,) array
        
        Raises
        ------
        InvalidArgumentError
            Wrong shape or non-finite values, or a result that overflows.
        MissingDataError
            The robot has no link inertias.
        """
    def distance(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], scene: typing.Any = None, self_collision: bool = True) -> float:
        """
        Signed minimum distance (m, negative when penetrating) at q over the self-collision pairs
        (self_collision_pairs, when self_collision) and every robot shape against every obstacle of
        scene (world frame, as fk); inf when nothing is checked (no scene and no pairs: a robot
        without geometry gives inf, not an error). C++: Robot::distance.
        
        Parameters
        ----------
        q : (n,) array
        scene : Scene or None
        self_collision : bool
        
        Raises
        ------
        InvalidArgumentError
            Wrong size or non-finite q.
        TypeError
            scene is not a Scene or None.
        MissingDataError
            The geometry is incomplete (collision_problem).
        """
    def fk(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4] or [N, 4, 4]"]:
        """
        Flange pose T_base_flange(q).
        
        Parameters
        ----------
        q : (n,) or (N, n) array
            Joint values (rad / m).
        
        Returns
        -------
        (4, 4) or (N, 4, 4) array
        
        Raises
        ------
        InvalidArgumentError
            Wrong shape or non-finite values.
        """
    def forward_dynamics(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[n]"]:
        """
        Forward dynamics qdd = M(q)^-1 (tau - C(q, qd) qd - g(q)) (eq. 3.40), through a Cholesky
        factorisation of M (never an explicit inverse).
        
        Parameters
        ----------
        q, qd, tau : (n,) arrays
        
        Returns
        -------
        (n,) array
            Joint accelerations.
        
        Raises
        ------
        InvalidArgumentError
            Wrong shape or non-finite values, or a result that overflows.
        MissingDataError
            The robot has no link inertias.
            Also raised (InvalidArgumentError) when M(q) is not positive definite.
        """
    def gravity_torque(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[n]"]:
        """
        Gravity torque g(q): the torque that holds the arm still against the robot's gravity.
        
        Parameters
        ----------
        q : (n,) array
        
        Returns
        -------
        (n,) array
        
        Raises
        ------
        InvalidArgumentError
            Wrong shape or non-finite values, or a result that overflows.
        MissingDataError
            The robot has no link inertias.
        """
    def in_collision(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], scene: typing.Any = None, self_collision: bool = True, clearance: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> bool:
        """
        True when distance(q, scene, self_collision) < clearance (m). Exact pair distances whose bounding
        spheres are already clearance apart are skipped.
        
        Raises
        ------
        As distance, and InvalidArgumentError for a non-finite clearance.
        """
    def inverse_dynamics(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[n]"]:
        """
        Inverse dynamics by recursive Newton-Euler: tau = M(q) qdd + C(q, qd) qd + g(q) (eq. 3.39).
        
        Parameters
        ----------
        q, qd, qdd : (n,) arrays
            Joint positions (rad | m), velocities and accelerations.
        
        Returns
        -------
        (n,) array
            Joint torques / forces (N m | N), rigid body only (no friction, no motor inertia).
        
        Raises
        ------
        InvalidArgumentError
            Wrong shape or non-finite values, or a result that overflows.
        MissingDataError
            The robot has no link inertias.
        """
    def jacobian(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, n]"]:
        """
        Geometric Jacobian of the flange origin, world frame, rows [v; omega].
        
        Returns
        -------
        (6, n) array
        """
    def jdot_qd(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
        """
        J̇(q, q̇)·q̇: classical linear acceleration of the flange origin and angular acceleration
        at q̈ = 0, world frame, rows [a; alpha].
        
        Returns
        -------
        (6,) array
        """
    def link_frames(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[len(links) + 2, 4, 4]"]:
        """
        All frames in the world frame, one per link.
        
        Returns
        -------
        (L + 2, 4, 4) array
            L = len(robot.links) (= n unless joints are coupled). [0] the base frame, [i] the frame of link i
            after joint i (z = joint axis i; for modified DH this is Craig's frame i), [L + 1] the flange.
        """
    def mass_matrix(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[n, n]"]:
        """
        Joint-space inertia matrix M(q) (the source's I*) by the composite-rigid-body algorithm.
        
        Parameters
        ----------
        q : (n,) array
        
        Returns
        -------
        (n, n) array
            Symmetric positive definite (kg m^2 | kg).
        
        Raises
        ------
        InvalidArgumentError
            Wrong shape or non-finite values, or a result that overflows.
        MissingDataError
            The robot has no link inertias.
        """
    def mid_configuration(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        Mid-point of the joint limits (0 for unlimited joints): the default IK seed.
        """
    def nonlinear_effects(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[n]"]:
        """
        C(q, qd) qd + g(q) in one Newton-Euler pass.
        
        Parameters
        ----------
        q, qd : (n,) arrays
        
        Returns
        -------
        (n,) array
        
        Raises
        ------
        InvalidArgumentError
            Wrong shape or non-finite values, or a result that overflows.
        MissingDataError
            The robot has no link inertias.
        """
    def with_collision_shapes(self, body: typing.Any, shapes: typing.Any) -> Robot:
        """
        A copy of the robot whose body `body` has these shapes (this robot is unchanged: a Robot is
        immutable, so a Solver or thread using it keeps what it had).
        
        Parameters
        ----------
        body : int or str
            Body index (0 = base, i = moved by link i) or name.
        shapes : sequence of Sphere, Capsule, Cylinder or Box
            In that body's frame (link_frames(q)[body]).
        
        Raises
        ------
        InvalidArgumentError
            Unknown body, or a HalfSpace (an obstacle, not robot geometry).
        TypeError
            Something other than a shape.
        """
    def with_disabled_collisions(self, pairs: collections.abc.Iterable) -> Robot:
        """
        A copy of the robot with these body pairs (indices or names) excluded from self-collision
        (replacing the disabled pairs it had; adjacent bodies are never checked).
        """
    def within_limits(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tol: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> bool:
        """
        True when lower - tol <= q <= upper + tol.
        """
    @property
    def base(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        (4, 4) world_T_frame0.
        """
    @property
    def body_names(self) -> list[str]:
        """
        Names of the bodies (links + 1): body 0 is the base (frame link_frames(q)[0]), body i moves with
        link i (frame link_frames(q)[i]); the tool belongs to the last body. URDF: the link each moving
        joint moves (the base link for body 0); other robots: 'base', 'link1', ...
        """
    @property
    def collision_problem(self) -> str:
        """
        Why the geometry is incomplete (a URDF mesh that is not STL or was not found), '' when complete;
        distance and in_collision raise MissingDataError with it.
        """
    @property
    def collision_shapes(self) -> dict:
        """
        dict body name -> list of shapes in that body's frame, in body order (a copy).
        """
    @property
    def coupled(self) -> bool:
        """
        True when some link follows a coupled (mimic) joint.
        """
    @property
    def couplings(self) -> list[tuple[int, float, float]]:
        """
        Per link, (coordinate, multiplier, offset): link i moves by multiplier * q[coordinate] + offset
        ((i, 1.0, 0.0) for every link of a robot without coupled (mimic) joints).
        """
    @property
    def disabled_collisions(self) -> list:
        """
        Body pairs (names) excluded from self-collision besides the adjacent ones (SRDF, or set).
        """
    @property
    def dof(self) -> int:
        """
        Number of independent coordinates n (the size of q); len(links) unless joints are coupled.
        """
    @property
    def gravity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) gravity in the world frame (m/s^2).
        """
    @property
    def has_inertias(self) -> bool:
        """
        True when usable link inertias are present.
        """
    @property
    def inertia_problem(self) -> str:
        """
        Why the given link inertias are unusable for dynamics ('' when usable or absent).
        """
    @property
    def inertias(self) -> typing.Any:
        """
        Link inertias (list[Inertia]) or None.
        """
    @property
    def joint_names(self) -> list[str]:
        """
        Name per coordinate (n entries): the joint's name; a mimic joint's master's for a coupled coordinate.
        """
    @property
    def joint_types(self) -> list[JointType]:
        """
        Joint type per coordinate (n entries).
        """
    @property
    def links(self) -> list[Link]:
        """
        The links of the chain.
        """
    @property
    def lower(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) lower joint limits (-inf for unlimited).
        """
    @property
    def name(self) -> str:
        """
        Display name.
        """
    @property
    def reach_center(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) world frame: origin of the frame joint 1 moves in (base @ links[0].fixed).
        """
    @property
    def reach_radius(self) -> float:
        """
        Upper bound (m) on the flange's distance from reach_center over all q within the limits:
        the later fixed translations, the tool's and each prismatic joint's largest travel
        (inf for an unlimited prismatic joint). A target beyond it is Status.OutOfReach.
        """
    @property
    def self_collision_pairs(self) -> list:
        """
        The body pairs self-collision checks: both have shapes, not adjacent, not disabled.
        """
    @property
    def tool(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        (4, 4) frame_n_T_flange.
        """
    @property
    def upper(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) upper joint limits (+inf for unlimited).
        """
class ModelWarning(UserWarning):
    """
    A robot loaded, but part of its data is unusable, approximate or suspicious: link inertias unusable for dynamics (kinematics and IK are unaffected; dynamics raise MissingDataError naming the link), STL collision meshes replaced by conservative bounding shapes, or a joint whose lower and upper limits are equal.
    """
class ModelFile:
    """
    A validated directik model file (JSON), before it becomes a Robot.
    """
    def robot(self) -> Robot:
        """
        The Robot the file describes (a bare directik._core.Robot; Robot.from_file wraps it).
        """
    @property
    def base(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"] | None:
        """
        (4, 4) base_transform as written, or None.
        """
    @property
    def collision_shapes(self) -> list[tuple[str, list[Sphere | Capsule | Cylinder | Box | HalfSpace]]]:
        """
        'collision' 'shapes': (body name, shapes in the convention's frame) pairs in file order.
        """
    @property
    def convention(self) -> DHConvention:
        """
        DH convention of the rows.
        """
    @property
    def couplings(self) -> typing.Any:
        """
        Per row (coordinate, multiplier, offset) of coupled (mimic) joints, or None.
        """
    @property
    def disabled_collisions(self) -> list[tuple[str, str]]:
        """
        'collision' 'disabled': (body name, body name) pairs.
        """
    @property
    def gravity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"] | None:
        """
        (3,) gravity, or None (default).
        """
    @property
    def inertias(self) -> list[Inertia] | None:
        """
        Link inertias in the convention's frames, or None.
        """
    @property
    def joint_names(self) -> list[str]:
        """
        Coordinate names given with couplings (may be empty).
        """
    @property
    def lower(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"] | None:
        """
        (n,) lower joint limits, or None (unlimited).
        """
    @property
    def name(self) -> str:
        """
        Display name ('key', else 'name', else 'robot').
        """
    @property
    def rows(self) -> list[DHRow]:
        """
        The DH rows.
        """
    @property
    def tool(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"] | None:
        """
        (4, 4) tool_transform as written, or None.
        """
    @property
    def upper(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"] | None:
        """
        (n,) upper joint limits, or None (unlimited).
        """
class Pattern(enum.Enum):
    """
    Exploration pattern of the direct search (source §3.2.2).
    
    Members
    -------
    Simple
        one joint at a time, +-step: 2n trials
    Factorial
        every joint perturbed, all sign combinations: 2^n trials
    Exhaustive
        all combinations of -, 0, +: 3^n - 1 trials
    ExactCoordinate
        each joint in turn to its exact best value from the one-joint closed form: n trials
    """
    ExactCoordinate: typing.ClassVar[Pattern]
    Exhaustive: typing.ClassVar[Pattern]
    Factorial: typing.ClassVar[Pattern]
    Simple: typing.ClassVar[Pattern]
    @classmethod
    def __new__(cls, value):
        ...
class Decision(enum.Enum):
    """
    Decision rule choosing the next base point (source §3.2.3).
    
    Members
    -------
    SteepestDescent
        evaluate all trials, take the best
    Opportunistic
        take the first improving trial
    PatternMove
        Hooke-Jeeves: repeat a successful move while it pays
    """
    Opportunistic: typing.ClassVar[Decision]
    PatternMove: typing.ClassVar[Decision]
    SteepestDescent: typing.ClassVar[Decision]
    @classmethod
    def __new__(cls, value):
        ...
class ErrorFunction(enum.Enum):
    """
    Cartesian error minimised by the search (source eqs. 3.47-3.54).
    
    Members
    -------
    Squared
        E_p^2 + (c^2/2) sum (r_ij - r_ijD)^2 (smooth; the default)
    SumRotationElements
        E_p + c E_o, E_o of eq. 3.54
    SumXYZAngles
        E_p + c E_o, E_o of eq. 3.49 / 3.53
    """
    Squared: typing.ClassVar[ErrorFunction]
    SumRotationElements: typing.ClassVar[ErrorFunction]
    SumXYZAngles: typing.ClassVar[ErrorFunction]
    @classmethod
    def __new__(cls, value):
        ...
class SearchStep(enum.Enum):
    """
    SEARCH step of the exact-coordinate search (search/poll). GaussNewton, Curvature and
    Secant evaluate derivatives of the scalar error (slopes and a Hessian model) and solve
    an n x n system by Cholesky; Off evaluates none.
    
    Members
    -------
    Off
        poll only: coordinate sweeps and the decision's move; no derivative evaluated
    Curvature
        damped Newton step on the error's gradient and exact Hessian, from one forward pass
    Secant
        quasi-Newton step: the error's gradient and exact curvatures, BFGS-updated
    GaussNewton
        damped Gauss-Newton step (the default): the error's gradient and the first-derivative part of its Hessian
    """
    Curvature: typing.ClassVar[SearchStep]
    GaussNewton: typing.ClassVar[SearchStep]
    Off: typing.ClassVar[SearchStep]
    Secant: typing.ClassVar[SearchStep]
    @classmethod
    def __new__(cls, value):
        ...
class Strategy(enum.Enum):
    """
    How a new start is chosen after a local minimum or a stall.
    
    Members
    -------
    Restarts
        uniformly within the limits
    Annealing
        simulated annealing over the starts' end points
    """
    Annealing: typing.ClassVar[Strategy]
    Restarts: typing.ClassVar[Strategy]
    @classmethod
    def __new__(cls, value):
        ...
class Objective(enum.Enum):
    """
    What the freedom left by the task is used for.
    
    Members
    -------
    First
        the first configuration within tolerance (objective='none')
    Distance
        closest to the seed in joint space (weighted)
    Manipulability
        largest sqrt(det(J J^T)) (J for scoring only)
    JointCentering
        farthest from the joint limits
    Function
        smallest objective_function(q), a callable used by its values only (objective=f sets both)
    """
    Distance: typing.ClassVar[Objective]
    First: typing.ClassVar[Objective]
    Function: typing.ClassVar[Objective]
    JointCentering: typing.ClassVar[Objective]
    Manipulability: typing.ClassVar[Objective]
    @classmethod
    def __new__(cls, value):
        ...
class JointScaling(enum.Enum):
    """
    Per-joint scale factors of the step.
    
    Members
    -------
    Uniform
        same step on every joint
    LeverArm
        revolute step ~ 1 / lever arm, the norm of z_i x (p_flange - o_i); sizes steps only
    """
    LeverArm: typing.ClassVar[JointScaling]
    Uniform: typing.ClassVar[JointScaling]
    @classmethod
    def __new__(cls, value):
        ...
class Status(enum.Enum):
    """
    How a solve ended.
    
    Members
    -------
    Converged
        within tolerance
    LocalMinimum
        not reached: no better trial at the step resolution, on every start
    Stalled
        not reached: progress too slow on every start
    MaxEvaluations
        not reached: evaluation budget spent
    MaxIterations
        not reached: iteration budget spent
    TimeLimit
        not reached: wall-clock budget spent
    Interrupted
        not reached: stopped by the caller (Ctrl-C)
    OutOfReach
        beyond the robot's reach bound (Robot.reach_radius around Robot.reach_center): no search ran
    InCollision
        reached, but only in collision: q meets the task, its clearance is below the option clearance
    ConstraintViolated
        reached, but only violating a constraint: q meets the task, some constraint g(q) < 0
    """
    ConstraintViolated: typing.ClassVar[Status]
    Converged: typing.ClassVar[Status]
    InCollision: typing.ClassVar[Status]
    Interrupted: typing.ClassVar[Status]
    LocalMinimum: typing.ClassVar[Status]
    MaxEvaluations: typing.ClassVar[Status]
    MaxIterations: typing.ClassVar[Status]
    OutOfReach: typing.ClassVar[Status]
    Stalled: typing.ClassVar[Status]
    TimeLimit: typing.ClassVar[Status]
    @classmethod
    def __new__(cls, value):
        ...
class Task:
    """
    What the flange must achieve: Task.pose(T, bounds=None), Task.position(p),
    Task.pointing(p, direction, axis=(0, 0, 1)). A 4x4 pose where a task is expected means
    Task.pose(T).
    """
    class Kind(enum.Enum):
        """
        Which kind of task.
        
        Members
        -------
        Pose
            the whole pose, optionally with bounds (Task.pose)
        Position
            the flange origin only (Task.position)
        Pointing
            the origin and one flange axis along a direction (Task.pointing)
        """
        Pointing: typing.ClassVar[Task.Kind]
        Pose: typing.ClassVar[Task.Kind]
        Position: typing.ClassVar[Task.Kind]
        @classmethod
        def __new__(cls, value):
            ...
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    @staticmethod
    def pointing(p: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], direction: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], axis: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] = (0, 0, 1)) -> Task:
        """
        The flange origin at p and the flange's axis (flange frame) parallel to direction (base frame);
        free rotation about it.
        """
    @staticmethod
    def pose(T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], bounds: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None) -> Task:
        """
        The full flange pose T (4x4). bounds (6,) >= 0: allowed slack per error component in the target
        frame [x, y, z, rx, ry, rz] (m, rad); inf frees one rotation axis (e.g. [0, 0, 0, 0, 0, inf]: free
        rotation about the target's z axis) or all three; free position components are not supported.
        """
    @staticmethod
    def position(p: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Task:
        """
        The flange origin at p (3,), base frame; orientation free.
        """
    def __getstate__(self) -> tuple[Task.Kind, numpy.typing.NDArray[numpy.float64], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    def satisfied(self, T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tolerance: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        """
        Every constrained component of the error of pose T below tolerance + bound.
        """
    @property
    def axis(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def bounds(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def direction(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def kind(self) -> Task.Kind:
        ...
    @property
    def target(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        (4, 4): the pose (Pose) or the point in target[:3, 3]
        """
class SolverOptions:
    """
    Options of the direct-search solver: ``SolverOptions(**options)`` takes any field by name
    (enum fields also as lowercase names, ``pattern='exhaustive'``; see directik.Solver for
    each and its default). An unknown name or a value of the wrong kind raises
    InvalidArgumentError; value ranges are checked when a Solver is built.
    """
    decision: Decision
    objective: Objective
    pattern: Pattern
    scaling: JointScaling
    search_step: SearchStep
    strategy: Strategy
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    def __getstate__(self) -> typing.Any:
        ...
    def __init__(self, **kwargs) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    @property
    def annealing_cooling(self) -> float:
        """
        temperature factor per new start
        """
    @annealing_cooling.setter
    def annealing_cooling(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def annealing_step(self) -> float:
        """
        fraction of each joint's range
        """
    @annealing_step.setter
    def annealing_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def clearance(self) -> float:
        """
        m: distance a collision-free q keeps (>= 0)
        """
    @clearance.setter
    def clearance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def constraints(self) -> list:
        """
        callables g(q) -> float; a returned q is feasible when g(q) >= 0 for each
        """
    @constraints.setter
    def constraints(self, arg1: typing.Any) -> None:
        ...
    @property
    def contraction(self) -> float:
        ...
    @contraction.setter
    def contraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def error_function(self) -> ErrorFunction:
        """
        error function the search minimises (SolveResult.error is its value)
        """
    @error_function.setter
    def error_function(self, arg0: ErrorFunction) -> None:
        ...
    @property
    def expansion(self) -> float:
        ...
    @expansion.setter
    def expansion(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def initial_step(self) -> float:
        """
        rad, times the joint scale
        """
    @initial_step.setter
    def initial_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_evaluations(self) -> int:
        ...
    @max_evaluations.setter
    def max_evaluations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_restarts(self) -> int:
        """
        new starts allowed after the first (SolveResult.restarts counts those used)
        """
    @max_restarts.setter
    def max_restarts(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_scale_adaptations(self) -> int:
        ...
    @max_scale_adaptations.setter
    def max_scale_adaptations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_time(self) -> float:
        """
        s
        """
    @max_time.setter
    def max_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def objective_function(self) -> typing.Any:
        """
        Objective.Function: the cost f(q) -> float minimised (None: unset); objective=f sets it
        """
    @objective_function.setter
    def objective_function(self, arg1: typing.Any) -> None:
        ...
    @property
    def objective_starts(self) -> int:
        """
        further solutions screened before the refinement, the lowest cost refined; -1: per objective (16 for Distance and Manipulability, 0 otherwise)
        """
    @objective_starts.setter
    def objective_starts(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def objective_weights(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        Distance: per-joint weights >= 0 (empty: all 1)
        """
    @objective_weights.setter
    def objective_weights(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def orientation_scale(self) -> float:
        """
        c (m/rad); <= 0: automatic
        """
    @orientation_scale.setter
    def orientation_scale(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resolution(self) -> float:
        """
        rad / m
        """
    @resolution.setter
    def resolution(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rng_seed(self) -> int:
        ...
    @rng_seed.setter
    def rng_seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def scene(self) -> typing.Any:
        """
        obstacles (directik.Scene, base frame) the returned q must keep clearance from; None: none
        """
    @scene.setter
    def scene(self, arg1: typing.Any) -> None:
        ...
    @property
    def search_switch(self) -> float:
        """
        the SEARCH step joins once a sweep lowers the error by less than this factor
        """
    @search_switch.setter
    def search_switch(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def self_collision(self) -> bool:
        """
        also keep the robot's links clear of each other (its collision shapes)
        """
    @self_collision.setter
    def self_collision(self, arg0: bool) -> None:
        ...
    @property
    def stall_factor(self) -> float:
        ...
    @stall_factor.setter
    def stall_factor(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stall_iterations(self) -> int:
        ...
    @stall_iterations.setter
    def stall_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tolerance(self) -> float:
        """
        every component of p - p_target (m) and of the rotation vector of R_target^T R (rad) below it
        """
    @tolerance.setter
    def tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SolveResult:
    """
    Outcome of one solve.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    def __getstate__(self) -> typing.Any:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    @property
    def clearance(self) -> float:
        """
        m: the robot's distance at q (negative: penetration) when scene or self_collision is set, else NaN
        """
    @property
    def constraint_value(self) -> float:
        """
        the smallest constraint value g(q) (>= 0: every constraint met); NaN without constraints
        """
    @property
    def elapsed(self) -> float:
        """
        s
        """
    @property
    def error(self) -> float:
        """
        value of the error function driving the search
        """
    @property
    def evaluations(self) -> int:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def link_products(self) -> int:
        ...
    @property
    def model_steps(self) -> int:
        """
        accepted SEARCH steps (of the quadratic model)
        """
    @property
    def objective_value(self) -> float:
        """
        the objective at q (distance, manipulability or centering measure); NaN for objective='none'
        """
    @property
    def orientation_error(self) -> float:
        """
        rad, angle of R_target^T R
        """
    @property
    def position_error(self) -> float:
        """
        m
        """
    @property
    def q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) best joint vector found (within limits)
        """
    @property
    def restarts(self) -> int:
        ...
    @property
    def status(self) -> Status:
        ...
    @property
    def step(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) per-joint step of the last exploration (pattern search)
        """
    @property
    def success(self) -> bool:
        """
        status == Status.Converged
        """
class Solver:
    """
    Direct-search IK solver bound to one robot; reuse it for many solves. Not thread-safe:
    one Solver per thread (the robot may be shared); an overlapping second solve raises.
    """
    def __init__(self, robot: Robot, options: SolverOptions = ...) -> None:
        """
        Parameters
        ----------
        robot : Robot
        options : SolverOptions
        
        Raises
        ------
        InvalidArgumentError
            Invalid options.
        """
    def error_at(self, target: typing.Any, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
        """
        Value of the error function at q (what the search minimises).
        """
    def solve(self, target: typing.Any, seed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None) -> SolveResult:
        """
        Solve for a flange pose.
        
        Parameters
        ----------
        target : (4, 4) array
            Rigid transform T_base_flange.
        seed : (n,) array or None
            Start, within limits; None = mid-point of the limits.
        
        Returns
        -------
        SolveResult
        
        Raises
        ------
        InvalidArgumentError
            Non-rigid or non-finite target, seed of the wrong length, non-finite or outside the limits.
        """
    @property
    def options(self) -> SolverOptions:
        """
        SolverOptions in use
        """
    @property
    def orientation_scale(self) -> float:
        """
        c in use (m/rad)
        """
class Sphere:
    """
    A ball: the points within radius of center (m). Immutable.
    
    As link geometry it is given in the link frame, as an obstacle in the base frame.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    def __copy__(self) -> Sphere:
        ...
    def __deepcopy__(self, memo: typing.Any) -> Sphere:
        ...
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"], float]:
        ...
    def __init__(self, center: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], radius: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Parameters
        ----------
        center : (3,) array
            Centre (m).
        radius : float
            Radius (m), >= 0.
        
        Raises
        ------
        InvalidArgumentError
            Non-finite center, negative / NaN / infinite radius.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    def transformed(self, T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Sphere:
        """
        The shape moved by T: given in frame F, with T the pose of F in frame G, it comes back in G
        (link frame -> base frame: T is the link's pose).
        
        Parameters
        ----------
        T : (4, 4) array
        
        Raises
        ------
        InvalidArgumentError
            T is not a rigid transform.
        """
    @property
    def center(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Centre (m).
        """
    @property
    def radius(self) -> float:
        """
        Radius (m).
        """
class Capsule:
    """
    A capsule: the segment a-b swept by a ball of the given radius (m). Immutable.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    def __copy__(self) -> Capsule:
        ...
    def __deepcopy__(self, memo: typing.Any) -> Capsule:
        ...
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"], float]:
        ...
    def __init__(self, a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], radius: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Parameters
        ----------
        a : (3,) array
            One end point of the segment (m).
        b : (3,) array
            The other end point (m); b == a gives a sphere.
        radius : float
            Radius (m), >= 0.
        
        Raises
        ------
        InvalidArgumentError
            Non-finite end points, negative / NaN / infinite radius.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    def transformed(self, T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Capsule:
        """
        The shape moved by T: given in frame F, with T the pose of F in frame G, it comes back in G
        (link frame -> base frame: T is the link's pose).
        
        Parameters
        ----------
        T : (4, 4) array
        
        Raises
        ------
        InvalidArgumentError
            T is not a rigid transform.
        """
    @property
    def a(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        First end point (m).
        """
    @property
    def b(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Second end point (m).
        """
    @property
    def radius(self) -> float:
        """
        Radius (m).
        """
class Cylinder:
    """
    A solid circular cylinder along the z axis of pose, centred at its origin (URDF's
    <cylinder>: length along z). Immutable.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    def __copy__(self) -> Cylinder:
        ...
    def __deepcopy__(self, memo: typing.Any) -> Cylinder:
        ...
    def __getstate__(self) -> tuple[numpy.typing.NDArray[numpy.float64], float, float]:
        ...
    def __init__(self, pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], radius: typing.SupportsFloat | typing.SupportsIndex, length: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Parameters
        ----------
        pose : (4, 4) array
            The cylinder's frame; its z axis is the axis.
        radius : float
            Radius (m), >= 0.
        length : float
            Full length along z (m), >= 0.
        
        Raises
        ------
        InvalidArgumentError
            pose is not a rigid transform; negative / NaN / infinite radius or length.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    def transformed(self, T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Cylinder:
        """
        The shape moved by T: given in frame F, with T the pose of F in frame G, it comes back in G
        (link frame -> base frame: T is the link's pose).
        
        Parameters
        ----------
        T : (4, 4) array
        
        Raises
        ------
        InvalidArgumentError
            T is not a rigid transform.
        """
    @property
    def length(self) -> float:
        """
        Full length along z (m).
        """
    @property
    def pose(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Frame (4, 4).
        """
    @property
    def radius(self) -> float:
        """
        Radius (m).
        """
class Box:
    """
    A solid box centred at pose's origin, edges along pose's axes (half extents in m). Immutable.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    def __copy__(self) -> Box:
        ...
    def __deepcopy__(self, memo: typing.Any) -> Box:
        ...
    def __getstate__(self) -> tuple[numpy.typing.NDArray[numpy.float64], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        ...
    def __init__(self, pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], half_extents: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        """
        Parameters
        ----------
        pose : (4, 4) array
            The box's frame.
        half_extents : (3,) array
            Half the edge lengths along pose's x, y, z (m), each >= 0 (URDF's <box size> is twice this).
        
        Raises
        ------
        InvalidArgumentError
            pose is not a rigid transform; a negative / NaN / infinite half extent.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    def transformed(self, T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Box:
        """
        The shape moved by T: given in frame F, with T the pose of F in frame G, it comes back in G
        (link frame -> base frame: T is the link's pose).
        
        Parameters
        ----------
        T : (4, 4) array
        
        Raises
        ------
        InvalidArgumentError
            T is not a rigid transform.
        """
    @property
    def half_extents(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Half edge lengths (m).
        """
    @property
    def pose(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Frame (4, 4).
        """
class HalfSpace:
    """
    A half-space obstacle {x : normal . x < offset}: normal (0, 0, 1), offset 0 is
    everything below z = 0. Immutable; the normal is stored normalised (and the offset
    divided by its length, so the set is the one given).
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    def __copy__(self) -> HalfSpace:
        ...
    def __deepcopy__(self, memo: typing.Any) -> HalfSpace:
        ...
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"], float]:
        ...
    def __init__(self, normal: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], offset: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Parameters
        ----------
        normal : (3,) array
            Points out of the obstacle; any non-zero length.
        offset : float
            m (for a unit normal).
        
        Raises
        ------
        InvalidArgumentError
            Non-finite values or |normal| < 1e-12.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    def transformed(self, T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> HalfSpace:
        """
        The shape moved by T: given in frame F, with T the pose of F in frame G, it comes back in G
        (link frame -> base frame: T is the link's pose).
        
        Parameters
        ----------
        T : (4, 4) array
        
        Raises
        ------
        InvalidArgumentError
            T is not a rigid transform.
        """
    @property
    def normal(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Unit normal (out of the obstacle).
        """
    @property
    def offset(self) -> float:
        """
        Offset (m) for the unit normal.
        """
class Scene:
    """
    Obstacles in the robot's base frame: a fixed sequence of shapes.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        """
    def __getitem__(self, i: typing.SupportsInt | typing.SupportsIndex) -> Sphere | Capsule | Cylinder | Box | HalfSpace:
        ...
    def __getstate__(self) -> tuple[list[Sphere | Capsule | Cylinder | Box | HalfSpace]]:
        ...
    def __init__(self, shapes: collections.abc.Sequence[Sphere | Capsule | Cylinder | Box | HalfSpace]) -> None:
        """
        Parameters
        ----------
        shapes : sequence of Sphere, Capsule, Cylinder, Box or HalfSpace
            The obstacles, in the base frame.
        """
    def __iter__(self) -> collections.abc.Iterator:
        ...
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    def distance(self, shape: Sphere | Capsule | Cylinder | Box | HalfSpace) -> float:
        """
        Smallest signed distance (m) from shape (base frame) to an obstacle; inf for an empty scene.
        """
    @property
    def shapes(self) -> list[Sphere | Capsule | Cylinder | Box | HalfSpace]:
        """
        The obstacles (a list copy).
        """
def _restore(arg0: type, arg1: typing.Any) -> typing.Any:
    """
    Unpickling below protocol 2: cls.__new__(cls), then __setstate__(state).
    """
def bounding_shape(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Sphere | Capsule | Cylinder | Box | HalfSpace:
    """
    A bounded shape containing every point (so their convex hull, e.g. a mesh given by its vertices):
    the smallest by volume of a sphere, the box along the principal axes and a capsule along the
    major axis, grown by 1e-9 of the extent. What Robot.from_urdf makes of an STL mesh.
    
    Parameters
    ----------
    points : (N, 3) array
    
    Returns
    -------
    Sphere, Box or Capsule
    
    Raises
    ------
    InvalidArgumentError
        No points, a wrong shape or a non-finite value.
    """
def checked_pose(T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], what: str = 'pose') -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
    """
    The (4, 4) pose as every function taking a pose accepts it: a rotation block within
    ROTATION_TOLERANCE of orthonormal projected onto SO(3), anything else refused.
    
    Raises
    ------
    InvalidArgumentError
        Not finite, last row not [0 0 0 1], defect above the tolerance, det < 0.
    """
def inertias_to_link_frames(rows: collections.abc.Sequence[DHRow], convention: DHConvention, inertias: collections.abc.Sequence[Inertia]) -> list[Inertia]:
    """
    Link inertias given in the convention's DH frames, re-expressed in the robot's link frames.
    """
def links_from_dh(rows: collections.abc.Sequence[DHRow], convention: DHConvention) -> tuple[list[Link], numpy.typing.NDArray[numpy.float64]]:
    """
    Convert DH rows to robot links.
    
    Returns
    -------
    (links, tail) : (list[Link], (4, 4) array)
        tail is the transform that must precede the tool (identity for modified DH).
    """
def min_joint_acceleration(robot: Robot, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], *, damping: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[n]"]:
    """
    Compiled entry point of directik.rates.min_joint_acceleration; see that function's documentation.
    """
def min_joint_speed(robot: Robot, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], *, damping: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[n]"]:
    """
    Compiled entry point of directik.rates.min_joint_speed; see that function's documentation.
    """
def min_joint_torque(robot: Robot, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], *, damping: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple:
    """
    Compiled entry point of directik.rates.min_joint_torque; see that function's documentation.
    """
def min_kinetic_energy(robot: Robot, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], *, damping: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[n]"]:
    """
    Compiled entry point of directik.rates.min_kinetic_energy; see that function's documentation.
    """
def nearest_rotation(R: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Nearest rotation matrix to a (3, 3) matrix (Frobenius norm): U V^T of its SVD.
    
    Raises
    ------
    InvalidArgumentError
        Not finite, or det <= 0 (a reflection or singular).
    """
def orthonormalize(T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
    """
    Nearest rigid transform to a (4, 4) matrix: the rotation block replaced by its nearest
    rotation (polar decomposition), the translation kept.
    
    Raises
    ------
    InvalidArgumentError
        Not finite, last row not [0 0 0 1], det of the rotation block <= 0.
    """
def read_model_file(path: str) -> ModelFile:
    """
    Read and validate a model file (JSON).
    
    Raises
    ------
    InvalidArgumentError
        Unreadable file, malformed JSON or a schema violation (the message names the key).
    """
def shape_distance(a: Sphere | Capsule | Cylinder | Box | HalfSpace, b: Sphere | Capsule | Cylinder | Box | HalfSpace) -> float:
    """
    Signed distance between two shapes (m): the gap when apart, minus the penetration depth (the
    shortest translation that separates them) when they overlap, 0 when touching.
    
    Closed forms for sphere / capsule pairs, half-space against any shape, sphere-box and
    sphere-cylinder; GJK (apart) and EPA or, for two boxes, the separating axes (overlapping) for the
    others. Two half-spaces: -(offset_a + offset_b) when their normals are opposite, else -inf.
    
    Parameters
    ----------
    a : Sphere, Capsule, Cylinder, Box or HalfSpace
    b : Sphere, Capsule, Cylinder, Box or HalfSpace
    
    Returns
    -------
    float
    """
def solve_all_classes(robot: Robot, free: Robot, options: SolverOptions, target: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], seed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], separation: typing.SupportsFloat | typing.SupportsIndex, max_starts: typing.SupportsInt | typing.SupportsIndex, patience: typing.SupportsInt | typing.SupportsIndex, estimate: bool, count_bound: typing.SupportsInt | typing.SupportsIndex, max_time: typing.SupportsFloat | typing.SupportsIndex, rng_seed: typing.SupportsInt | typing.SupportsIndex, round_size: typing.SupportsInt | typing.SupportsIndex, polish_tolerance: typing.SupportsFloat | typing.SupportsIndex, map_signs: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], map_shifts: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], flip_signs: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], flip_shifts: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], start_lo: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], start_hi: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], max_twins: typing.SupportsInt | typing.SupportsIndex) -> dict:
    """
    Core of directik.solve_all: the classes of solutions modulo 2π of one pose target (the method: the
    docstring of directik.solve_all). Returns a dict: classes (k, n), orbit (k,), hits (per orbit),
    starts, timed_out, stopped, and rows: the classes placed within the limits, verified and sorted
    by distance to the seed (place_classes), or None where the caller must place them (a class with
    more than max_twins placements, a one-sided or very wide revolute limit).
    """
def solve_batch(robot: Robot, options: SolverOptions, targets: typing.Any, seeds: typing.Any = None, threads: typing.SupportsInt | typing.SupportsIndex = 0, progress: typing.Any = None) -> dict:
    """
    Core of directik.solve_batch: solves (N, 4, 4) targets (or a list of Tasks) on a thread pool; returns a dict of arrays.
    Ctrl-C raises KeyboardInterrupt (threads joined first); progress(k), if given, is called with the
    number of targets finished since its last call.
    """
def solve_path(robot: Robot, options: SolverOptions, targets: typing.Any, seed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], max_joint_step: typing.SupportsFloat | typing.SupportsIndex, progress: typing.Any = None) -> dict:
    """
    Core of directik.solve_path: warm-started solves along (N, 4, 4) targets (or a list of Tasks); returns a dict of arrays.
    Ctrl-C raises KeyboardInterrupt; progress(k) as for solve_batch.
    """
RATE_RANK_TOLERANCE: float = 1e-10
ROTATION_TOLERANCE: float = 1e-06
