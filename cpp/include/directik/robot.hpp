#pragma once
/// @file robot.hpp
/// The one robot representation: a serial chain of links, each a fixed rigid transform
/// followed by one joint motion about/along its local z axis. Loaders (modified DH,
/// standard DH, URDF, model files) all produce this form; nothing downstream knows
/// which was used.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "directik/collision.hpp"
#include "directik/transform.hpp"

namespace directik {

/// Joint motion type. Revolute: rotation about local z by q (rad). Prismatic:
/// translation along local z by q (m).
enum class JointType { Revolute, Prismatic };

/// One link of the chain: frame i = frame (i-1) * fixed * Motion(q_i).
struct Link {
  Transform fixed;                         ///< rigid transform from frame i-1 (after joint i-1)
  JointType type = JointType::Revolute;    ///< motion of joint i about/along local z
  std::string joint_name;                  ///< optional name (URDF joint name, "q1", ...)
};

/// Which coordinate of q moves a link (a coupled, URDF `<mimic>`, joint): the link's joint value is
/// theta = multiplier * q[coordinate] + offset (rad | m). An ordinary joint is {its own index, 1, 0}.
struct Coupling {
  int coordinate = 0;       ///< index into q, 0 <= coordinate < Robot::dof()
  double multiplier = 1.0;  ///< finite, non-zero
  double offset = 0.0;      ///< finite (rad | m)
};

/// Rigid-body inertia of one link, expressed in that link's frame (frame i, after joint i).
struct Inertia {
  double mass = 0.0;                              ///< kg
  Vector3 com = Vector3::Zero();                  ///< centre of mass in frame i (m)
  Matrix3 inertia_com = Matrix3::Zero();          ///< 3x3 inertia about the COM, axes of frame i (kg m^2)
};

namespace detail {
/// Relative tolerance of the inertia checks (see inertia_problem).
inline constexpr double kInertiaTolerance = 1e-9;

/// Why a rigid-body inertia cannot be used for dynamics, or "" when it can. The rule: mass and
/// every entry finite, mass >= 0, a finite scale s (below), and the inertia about the COM symmetric and positive
/// semi-definite to within kInertiaTolerance * s, where s is the body's inertia scale
/// s = max(largest |principal moment|, m |com|^2, m (1 mm)^2) - the size of the inertia the
/// joint feels about the link frame origin (parallel-axis term included), with the mass spread
/// over at least a millimetre. Round-off in a file (-5e-20 against s = 5e-4) is zero; a tensor
/// that is negative on the scale of the body is not. The triangle inequality between principal
/// moments is not required: the dynamics (RNEA, CRBA) need only m >= 0 and a positive
/// semi-definite tensor, and published models lump rotor inertia about the joint axis into the
/// link and break it (the PUMA 560's links 1 and 3).
std::string inertia_problem(const Inertia& inertia);

}  // namespace detail

/// Collision geometry of a robot, by body. Bodies are indexed by link, not by joint coordinate:
/// body 0 is the base body (fixed; its frame is link_frames()[0], the robot's base frame before
/// joint 1) and body i = 1..L (L = links().size()) the body that link i moves (frame
/// link_frames()[i]); the tool and whatever rides past the last joint belong to body L.
struct CollisionGeometry {
  /// One name per body (L + 1; unique, non-empty): URDF link names, or "base", "link1", ...
  std::vector<std::string> body_names;
  /// One list per body (L + 1) of shapes in that body's frame (no HalfSpace: a body is bounded).
  std::vector<std::vector<Shape>> shapes;
  /// Body pairs excluded from self-collision besides the adjacent ones (i, i + 1), which never
  /// count; any order, duplicates allowed.
  std::vector<std::pair<int, int>> disabled;
  /// One entry per body (L + 1): why its geometry is incomplete (a URDF mesh that could not be
  /// read as STL, ...), "" when it is complete. Queries on a robot with a problem throw MissingData.
  std::vector<std::string> problems;
};

struct DynamicsWorkspace;
namespace detail {
struct CollisionData;  // validated geometry with its broad-phase data (internal)
/// The geometry of a robot built without any: links + 1 bodies, no shapes (robot_collision.cpp).
std::shared_ptr<const CollisionData> default_collision_data(std::size_t links);
struct LinkForm;     // the cached DH form of a link (internal)
struct RobotAccess;  // the kernels' access to it (internal)
struct CollisionAccess;  // the search's reuse of a distance query's placed frames (internal)
}  // namespace detail
struct DHRow;

/// A serial robot: immutable, shareable across threads (the one robot representation; Python
/// `directik.Robot`).
///
/// Flange pose: T_base_flange(q) = base * prod_i (links[i].fixed * Motion_i(theta_i)) * tool.
/// Joint limits: lower <= q <= upper; a continuous joint has lower = -inf, upper = +inf.
///
/// Links and coordinates. A robot has links() (one per moving joint of the chain, each with its
/// own frame, inertia and link_frames() entry) and dof() independent coordinates q (what every
/// solve, limit, Jacobian column, torque and rate is about). Without couplings they are the same:
/// theta_i = q_i. With couplings (URDF `<mimic>` joints), link i moves by theta_i =
/// m_i q[c_i] + b_i (couplings()[i] = {c_i, m_i, b_i}), so one coordinate may drive several links
/// and dof() <= links().size(); the Jacobian, torques and inertia matrix are those of q
/// (J_q = J_theta A, tau_q = A^T tau_theta, M_q = A^T M_theta A with A = d theta / d q). The
/// limits are those of the coordinates: a loader intersects the limits of every link a
/// coordinate drives, mapped back through (theta - b) / m.
class Robot {
 public:
  /// Builds and validates a robot.
  /// @param links    the chain, at least one link
  /// @param lower    lower joint limits, size n (-inf allowed for continuous joints)
  /// @param upper    upper joint limits, size n (+inf allowed)
  /// @param base     world_T_frame0
  /// @param tool     frame_n_T_flange
  /// @param gravity  gravity acceleration in the world frame (m/s^2)
  /// @param inertias optional link inertias, size n when given
  /// @param name     display name
  /// @throws InvalidArgument on an empty chain, size mismatch (inertias included), NaN, lower > upper,
  ///         a translation over 1e6 m or a non-rigid transform.
  /// Unusable link inertias (see detail::inertia_problem) do not throw: the robot is built for
  /// kinematics and IK, has_inertias() is false, inertia_problem() says which link and why, and
  /// every dynamics function throws MissingData with that message.
  Robot(std::vector<Link> links, Eigen::VectorXd lower, Eigen::VectorXd upper,
        Transform base = Transform::identity(), Transform tool = Transform::identity(),
        Vector3 gravity = Vector3(0.0, 0.0, -9.81),
        std::optional<std::vector<Inertia>> inertias = std::nullopt, std::string name = "robot");
  /// A robot whose links follow coupled coordinates (see the class comment).
  /// @param couplings         one per link: the coordinate it follows, multiplier and offset
  /// @param coordinate_names  one per coordinate (size dof()); lower, upper are per coordinate
  /// @throws InvalidArgument as above, and on a coupling list of the wrong size, a coordinate index
  ///         out of range, a coordinate that drives no link, a zero or non-finite multiplier, a
  ///         non-finite offset, or a coordinate driving both revolute and prismatic links.
  /// Couplings that are the identity ({i, 1, 0} for every link i) give the uncoupled robot.
  Robot(std::vector<Link> links, std::vector<Coupling> couplings, std::vector<std::string> coordinate_names,
        Eigen::VectorXd lower, Eigen::VectorXd upper, Transform base = Transform::identity(),
        Transform tool = Transform::identity(), Vector3 gravity = Vector3(0.0, 0.0, -9.81),
        std::optional<std::vector<Inertia>> inertias = std::nullopt, std::string name = "robot");
  Robot(const Robot& other);
  Robot(Robot&& other) noexcept;
  Robot& operator=(const Robot& other);
  Robot& operator=(Robot&& other) noexcept;
  ~Robot();

  // Loaders: the names of Python's Robot.from_* (dh.cpp, urdf.cpp, model_file.cpp). Each
  // throws InvalidArgument with the reason (malformed table or file, missing link, ...).

  /// Robot from Craig's modified DH table (dh.hpp: DHRow); tool is frame_n_T_flange.
  static Robot from_modified_dh(const std::vector<DHRow>& rows, Eigen::VectorXd lower, Eigen::VectorXd upper,
                                Transform base = Transform::identity(), Transform tool = Transform::identity(),
                                Vector3 gravity = Vector3(0.0, 0.0, -9.81),
                                std::optional<std::vector<Inertia>> inertias = std::nullopt, std::string name = "robot");
  /// Robot from a standard (distal) DH table; tool is relative to the distal frame n, inertias
  /// are given in the distal frames.
  static Robot from_standard_dh(const std::vector<DHRow>& rows, Eigen::VectorXd lower, Eigen::VectorXd upper,
                                Transform base = Transform::identity(), Transform tool = Transform::identity(),
                                Vector3 gravity = Vector3(0.0, 0.0, -9.81),
                                std::optional<std::vector<Inertia>> inertias = std::nullopt, std::string name = "robot");
  /// Robot from the serial chain base_link -> tip_link of a URDF (urdf.cpp).
  /// @param path_or_xml  a file path, or the URDF XML text itself (a string whose first non-blank
  ///                     character is '<')
  /// @param base_link    the chain's first link: its frame is the robot's base (world) frame;
  ///                     empty: the root link (the one link that is no joint's child)
  /// @param tip_link     the chain's last link: its frame is the flange; empty: the leaf link
  ///                     below base_link when there is exactly one
  /// @param warnings     when not null, receives one message per warning (see below)
  ///
  /// Each moving joint (revolute, continuous, prismatic) becomes one Link whose fixed transform is
  /// (everything since the previous moving joint) · origin · R_axis, where R_axis turns local z
  /// onto the joint axis (any non-zero axis, normalised), so the joint moves about/along z as a
  /// Link requires. Fixed joints fold into the neighbouring transforms, and the inertials of the
  /// links they attach merge (parallel-axis theorem) into the moving body they ride on; what
  /// follows the last moving joint becomes the tool transform. Limits: continuous joints, and
  /// revolute/prismatic joints without <limit>, are unlimited; a missing lower/upper attribute is
  /// 0 (the URDF default).
  ///
  /// Refused with InvalidArgument, the message naming the file (or "URDF text"), the joint and the
  /// expected and actual value: malformed XML; a document that declares entities (<!ENTITY>: no
  /// entity expansion, no external entities) or an external DTD; xacro input (<xacro:...> elements or
  /// ${...} / $(...) substitutions; expand it first:
  /// `xacro robot.urdf.xacro > robot.urdf`); a missing link (the message lists the links); an empty
  /// base_link with several root links, or an empty tip_link with no or several leaves below the
  /// base (the message lists the roots and the leaves); two
  /// parents for one link or a cycle; no serial chain from base_link down to tip_link; floating or
  /// planar joints; a <mimic> joint whose master joint is not in the file, is itself a mimic joint
  /// (chained mimics), or has multiplier 0; malformed numbers or a zero axis; a <robot>, <link> or
  /// <joint> whose name is not valid UTF-8 (anywhere in the file, on the chain or not).
  ///
  /// <mimic> joints (coupled joints): a chain joint that mimics a joint J moves by
  /// multiplier * q_J + offset (URDF defaults 1 and 0). When J is in the chain, the two share J's
  /// coordinate; when J is not (the Panda's second finger, whose master is the first finger), J
  /// becomes a coordinate of its own, named after J, placed where the first of its links is. A
  /// coordinate's limits are its own (J's, for an outside master) intersected with each mimic
  /// joint's limits mapped back through (theta - offset) / multiplier.
  ///
  /// Warnings (appended to *warnings when given, never thrown): a moving joint with lower == upper
  /// (kept as a joint that its limits hold still, so q keeps one entry per URDF joint), a coupled
  /// coordinate whose joints' limits overlap in a single value (PR2's parallel-link joints mimic
  /// the finger with multiplier -1 but carry the finger's own limits: kept, held there), and link
  /// inertias unusable for dynamics (see detail::inertia_problem: the robot still loads for
  /// kinematics and IK; its dynamics throw MissingData naming the link). A URDF link with a
  /// negative mass makes the body it merges into unusable (its Inertia keeps that mass), whatever
  /// positive masses it is merged with.
  ///
  /// Collision geometry (CollisionGeometry; bodies as there): each chain link's <collision>
  /// elements, each with its <origin>, into the body that link rides on (links attached by fixed
  /// joints, on the chain or beside it, keep theirs in that body's frame). <sphere>, <box> (size =
  /// 2 half extents), <cylinder> (z axis) and <capsule radius length> (not in the URDF spec, as
  /// some tools write it: a cylinder of that length with hemispherical ends, z axis) are exact. An
  /// STL <mesh> (binary or ASCII; `scale` applied) becomes the smallest of a sphere, an oriented box
  /// and a capsule that contains every vertex (hence the mesh; never smaller), with one warning
  /// listing those links. Mesh files: a relative filename is resolved against the URDF file's folder
  /// (the current folder for URDF text), file:// is a path, package://pkg/rest is searched for in
  /// the URDF's folder and its parents (a folder pkg, or one that is itself named pkg). A mesh that
  /// cannot be used (another format such as .dae or .obj, a file or package not found, malformed
  /// STL) does not stop the load: its body's CollisionGeometry::problems entry says which link,
  /// which file and what to do (convert to STL, give primitives, or set shapes with
  /// with_collision_shapes), and collision queries throw MissingData with it. A negative, NaN or
  /// infinite size, a zero or non-finite scale, or a <collision> without one known geometry throws
  /// InvalidArgument naming the link.
  /// @param srdf  empty, a file path or the SRDF XML text: its <disable_collisions link1= link2=>
  ///              pairs (MoveIt's convention) are excluded from self-collision; pairs naming links
  ///              not on the robot, or two links of one body, are ignored. Adjacent bodies are
  ///              never checked.
  static Robot from_urdf(const std::string& path_or_xml, const std::string& base_link = "",
                         const std::string& tip_link = "", std::vector<std::string>* warnings = nullptr,
                         const std::string& srdf = "");
  /// Robot from a directik model file (JSON): read_model_file(path).robot() (model_file.hpp).
  /// @throws InvalidArgument as read_model_file and ModelFile::robot
  static Robot from_file(const std::string& path);

  /// Number of independent coordinates n (the size of q): links().size() without couplings.
  int dof() const { return static_cast<int>(lower_.size()); }
  const std::vector<Link>& links() const { return links_; }
  /// True when some link follows a coupling other than the identity (a mimic joint).
  bool coupled() const { return !couplings_.empty(); }
  /// One coupling per link ({i, 1, 0} for every link of an uncoupled robot).
  std::vector<Coupling> couplings() const;
  /// Name of each coordinate (size dof()): the joint name of an uncoupled link, the master joint's
  /// name for a coupled coordinate.
  const std::vector<std::string>& coordinate_names() const { return coordinate_names_; }
  /// Joint type of coordinate i: that of the links it drives.
  JointType coordinate_type(int i) const;
  /// theta = A q + b: the joint value of every link (links().size() entries) at q (dof() entries).
  void link_values(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> theta) const;
  /// theta_dot = A q_dot (link rates from coordinate rates; no offset).
  void link_rates(const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> theta_d) const;
  /// f_q = A^T f_theta: generalised forces of the coordinates from those of the links.
  void fold_link_forces(const Eigen::Ref<const Eigen::VectorXd>& f_theta, Eigen::Ref<Eigen::VectorXd> f_q) const;
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Transform& base() const { return base_; }
  const Transform& tool() const { return tool_; }
  const Vector3& gravity() const { return gravity_; }
  /// True when the robot has usable link inertias (dynamics can run).
  bool has_inertias() const { return inertias_.has_value(); }
  /// Why the link inertias given to the constructor are unusable for dynamics ("inertia of link 2
  /// (joint 'j2'): expected ..."); empty when they are usable or none were given.
  const std::string& inertia_problem() const { return inertia_problem_; }
  /// Link inertias; throws MissingData (naming the link when they were unusable) when the robot has none.
  const std::vector<Inertia>& inertias() const;
  const std::string& name() const { return name_; }
  /// True when coordinate i is revolute with no finite limits (it wraps to (-pi, pi]) and every
  /// link it drives turns by a whole multiple of it (an integer multiplier), so that q_i + 2 pi
  /// is the same pose.
  bool is_continuous(int i) const;
  /// Finite interval that random restarts draw joint i from: its limits where both are
  /// finite, otherwise one turn (revolute) or one metre (prismatic) next to the finite limit,
  /// or centred on 0 when the joint has none.
  std::pair<double, double> sample_interval(int i) const;
  /// Mid-point of the limits — the default IK seed: the finite limit of a one-sided joint, 0 for
  /// a joint with neither limit.
  Eigen::VectorXd mid_configuration() const;
  /// Centre of the reach sphere (world frame): the origin of the frame joint 1 moves in,
  /// base * links[0].fixed. Every flange position lies within reach_radius() of it.
  const Vector3& reach_center() const { return reach_center_; }
  /// A sound upper bound (m) on |p_flange(q) - reach_center()| over every q within the limits:
  /// the translations of links[1..n-1].fixed and of the tool, plus each prismatic joint's largest
  /// travel max(|lower|, |upper|); +inf when a prismatic joint is unlimited. Computed once, here.
  double reach_radius() const { return reach_radius_; }
  /// Throws InvalidArgument if q has the wrong size or is not finite.
  void check_configuration(const Eigen::Ref<const Eigen::VectorXd>& q, const char* what = "q") const;
  /// True when every q_i lies in [lower_i - tol, upper_i + tol].
  bool within_limits(const Eigen::Ref<const Eigen::VectorXd>& q, double tol = 0.0) const;

  // Kinematics (kinematics.cpp). Allocation-free: q is not validated here (the API edge does:
  // check_configuration); it must have dof() entries.

  /// Flange pose T_base_flange(q) (world frame = the frame base is expressed in).
  Transform fk(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// All frames: frames[0] = base, frames[i] = frame of link i after joint i (i = 1..L),
  /// frames[L+1] = flange, with L = links().size() (= dof() without couplings). frames must hold
  /// L + 2 entries.
  void link_frames(const Eigen::Ref<const Eigen::VectorXd>& q, Transform* frames) const;
  /// Geometric Jacobian of the flange origin in the world frame, rows [v; omega], 6 x n (see
  /// docs/architecture.md): revolute column [z_i x (p_e - p_i); z_i], prismatic [z_i; 0]; with
  /// couplings, column c is the sum over the links i of coordinate c of m_i times link i's column.
  void jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Matrix6Xd> J) const;
  /// J̇(q, q̇)·q̇: classical linear acceleration of the flange origin and angular acceleration
  /// at q̈ = 0, world frame, rows [a; alpha].
  Vector6 jdot_qd(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) const;

  // Collision geometry and distance queries (cpp/src/collision/robot_collision.cpp). The geometry is
  // part of the immutable robot: with_* return a new Robot and leave this one (and every Solver or
  // workspace built from it) as it is.

  /// Number of bodies, links().size() + 1 (CollisionGeometry).
  int body_count() const { return static_cast<int>(links_.size()) + 1; }
  /// The robot's collision geometry (a robot built without any: no shapes, bodies named "base",
  /// "link1", ..., "linkL").
  const CollisionGeometry& collision_geometry() const;
  /// Index of the body with that name.
  /// @throws InvalidArgument naming the bodies when there is none
  int body_index(const std::string& name) const;
  /// The body pairs (i < j) that self-collision checks: both bodies have shapes, they are not
  /// adjacent (j != i + 1) and not disabled; sorted.
  const std::vector<std::pair<int, int>>& self_collision_pairs() const;
  /// The first non-empty CollisionGeometry::problems entry ("" when the geometry is complete).
  const std::string& collision_problem() const;
  /// A copy of this robot with the given geometry.
  /// @throws InvalidArgument on sizes other than body_count(), an empty or repeated body name, a
  ///         HalfSpace among the shapes, or a disabled pair out of range
  Robot with_collision_geometry(CollisionGeometry geometry) const;
  /// A copy with body `body`'s shapes replaced (in that body's frame); clears that body's problem.
  /// @throws InvalidArgument on a body outside 0..L or a HalfSpace
  Robot with_collision_shapes(int body, std::vector<Shape> shapes) const;
  /// A copy with the disabled pairs replaced.
  /// @throws InvalidArgument on a body outside 0..L
  Robot with_disabled_collisions(std::vector<std::pair<int, int>> pairs) const;

  /// Signed minimum distance (m; negative when penetrating) over the self-collision pairs (when
  /// self_collision) and over every robot shape against every obstacle of scene (when not null),
  /// in the world frame fk() reports (scene shapes are given in it); +inf when nothing is checked.
  /// @param cap  exact when the distance is below cap; otherwise some value >= cap (pairs whose
  ///             bounding spheres are cap apart are not computed exactly: this is what makes a far
  ///             scene nearly free)
  /// Broad phase: one sphere per body, then one per shape, against the smallest distance so far.
  /// Allocation-free.
  /// @throws InvalidArgument on a wrong-size or non-finite q or a workspace built for other
  ///         geometry; MissingData when collision_problem() is not empty (and self_collision is
  ///         true or a scene is given)
  double distance(const Eigen::Ref<const Eigen::VectorXd>& q, const Scene* scene, bool self_collision,
                  CollisionWorkspace& ws, double cap = std::numeric_limits<double>::infinity()) const;
  /// distance(q, scene, self_collision, ws, clearance) < clearance (clearance in m, finite).
  /// @throws as distance, and InvalidArgument on a non-finite clearance
  bool in_collision(const Eigen::Ref<const Eigen::VectorXd>& q, const Scene* scene, bool self_collision,
                    double clearance, CollisionWorkspace& ws) const;

  // Dynamics (dynamics.hpp for DynamicsWorkspace and the conventions). Inputs are validated
  // (size, finiteness); nothing allocates: every buffer lives in the workspace, one per thread.
  // Each throws InvalidArgument on a wrong size or non-finite input or a workspace of the wrong
  // size, and MissingData when the robot has no usable link inertias.

  /// Inverse dynamics by recursive Newton–Euler: tau = M(q) q̈ + C(q, q̇) q̇ + g(q).
  /// @param q, qd, qdd  joint positions (rad | m), velocities, accelerations; n entries each
  /// @param tau         output joint torques / forces (N·m | N), n entries
  void inverse_dynamics(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                        Eigen::Ref<Eigen::VectorXd> tau) const;
  /// Bias torque C(q, q̇) q̇ (Coriolis and centripetal terms; no gravity): RNEA at q̈ = 0, g = 0.
  void bias(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
            const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> c) const;
  /// Gravity torque g(q): the torque that holds the arm still against the robot's gravity.
  void gravity_torque(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                      Eigen::Ref<Eigen::VectorXd> g) const;
  /// Nonlinear effects C(q, q̇) q̇ + g(q) in one RNEA pass (q̈ = 0, with gravity).
  void nonlinear_effects(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> h) const;
  /// Joint-space inertia matrix M(q) by the composite-rigid-body algorithm, O(n²), symmetric (n x n).
  void mass_matrix(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                   Eigen::Ref<Eigen::MatrixXd> M) const;
  /// Computes M(q) into ws.M and its Cholesky factor into ws.llt.
  /// @return false when M is not numerically positive definite (a joint that moves no inertia)
  bool factorize_mass_matrix(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Forward dynamics q̈ = M(q)⁻¹ (tau − C(q, q̇) q̇ − g(q)) through the Cholesky factor of M, which
  /// stays in ws.llt (and M in ws.M) for further solves at the same q.
  /// @return false (qdd set to NaN) when M is not positive definite
  bool forward_dynamics(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& tau,
                        Eigen::Ref<Eigen::VectorXd> qdd) const;

 private:
  friend struct detail::RobotAccess;
  friend struct detail::CollisionAccess;
  void set_reach();  ///< computes reach_center_ and reach_radius_ (robot.cpp, with the proof)
  void set_couplings(std::vector<Coupling> couplings, std::vector<std::string> names);  ///< checks them
  /// Link i's joint value at q: q[i], or m q[c] + b when coupled.
  double link_value(const Eigen::Ref<const Eigen::VectorXd>& q, std::size_t i) const {
    if (couplings_.empty()) return q[static_cast<Eigen::Index>(i)];
    const Coupling& k = couplings_[i];
    return k.multiplier * q[k.coordinate] + k.offset;
  }
  Transform fk_coupled(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  void jacobian_coupled(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Matrix6Xd> J) const;
  std::vector<Coupling> couplings_;          // one per link; empty when uncoupled (the identity)
  std::vector<std::string> coordinate_names_;  // one per coordinate
  std::vector<Link> links_;
  Eigen::VectorXd lower_, upper_;
  Transform base_, tool_;
  Vector3 gravity_;
  std::optional<std::vector<Inertia>> inertias_;
  std::string inertia_problem_;
  std::optional<std::vector<Inertia>> rejected_inertias_;  // the unusable inertias given, if any
  std::string name_;
  std::vector<detail::LinkForm> forms_;  // cached from links_ (see detail::LinkForm)
  bool base_identity_ = false, tool_identity_ = false;
  Vector3 reach_center_ = Vector3::Zero();
  double reach_radius_ = 0.0;
  // Collision geometry (robot_collision.cpp); null: none given (the default geometry).
  std::shared_ptr<const detail::CollisionData> collision_;
};


}  // namespace directik
