#pragma once
/// @file model_file.hpp
/// The directik model file: a JSON object describing a robot by its DH table (the bundled
/// robots, python/directik/robots/*.json, are examples). Keys:
///
///   dh                 required: non-empty list of rows {"a", "alpha", "d", "theta_offset",
///                      "type": "R" | "P"} (type optional, default "R"; "revolute"/"prismatic"
///                      accepted, any case)
///   convention         "craig_modified_dh" (default, also "modified") or "standard_dh" ("standard")
///   joint_limits       {"lower": [n], "upper": [n]}; absent = unlimited
///   base_transform     4x4 nested list, world_T_frame0
///   tool_transform     4x4 nested list, frame_n_T_flange
///   gravity            [gx, gy, gz] in the world frame, default [0, 0, -9.81]
///   inertial           list of n {"mass", "com": [3], "inertia_com": [[3] x 3]} in the
///                      convention's link frame i (Craig's frame i; distal frame i for standard DH)
///   key / name         display name (key wins; default "robot")
///   collision          {"shapes": {body: [shape, ...]}, "disabled": [[body, body], ...]}, both
///                      optional: body is a body name ("base", "link1", ... "linkn"; body 0 is the base,
///                      body i moves with joint i), shapes are in the convention's frame i like
///                      "inertial" (body 0: frame 0), each one of
///                        {"type": "sphere", "center": [3], "radius": r}
///                        {"type": "capsule", "a": [3], "b": [3], "radius": r}
///                        {"type": "cylinder", "pose": [[4] x 4], "radius": r, "length": l}  (axis z)
///                        {"type": "box", "pose": [[4] x 4], "half_extents": [3]}
///                      "disabled" pairs are excluded from self-collision (adjacent bodies never count)
///   couplings          coupled (mimic) joints, optional: one {"coordinate": int, "multiplier",
///                      "offset"} per dh row (link i moves by multiplier * q[coordinate] + offset;
///                      multiplier default 1, offset default 0); the coordinates are 0..k-1 and
///                      joint_limits then holds k values each (Robot's coupled constructor)
///   joint_names        optional with couplings: one name per coordinate
///
/// Unknown keys are ignored; a key whose value is null counts as absent. Numbers are JSON
/// numbers (booleans are not numbers). The parser is nlohmann/json.

#include <optional>
#include <string>
#include <vector>

#include "directik/collision.hpp"
#include "directik/dh.hpp"
#include "directik/robot.hpp"

namespace directik {

/// A validated model file, before it becomes a Robot (absent optional keys stay empty).
struct ModelFile {
  DHConvention convention = DHConvention::Modified;
  std::vector<DHRow> rows;
  std::optional<Eigen::VectorXd> lower, upper;   ///< joint limits; absent = unlimited
  std::optional<Matrix4> base, tool;             ///< as written (validated as rigid by the Robot)
  std::optional<Vector3> gravity;                ///< absent = (0, 0, -9.81)
  std::optional<std::vector<Inertia>> inertias;  ///< in the convention's link frames
  std::string name = "robot";
  /// "collision" "shapes": (body name, shapes in the convention's frame) in file order.
  std::vector<std::pair<std::string, std::vector<Shape>>> collision_shapes;
  /// "collision" "disabled": body name pairs.
  std::vector<std::pair<std::string, std::string>> disabled_collisions;
  std::vector<Coupling> couplings;       ///< one per row, or empty (uncoupled)
  std::vector<std::string> joint_names;  ///< one per coordinate with couplings, or empty

  /// The robot this file describes (Robot::from_modified_dh / from_standard_dh with the file's values).
  /// @throws InvalidArgument as those
  Robot robot() const;
};

/// Deepest nesting of objects and arrays a model file may hold (the top-level object is one
/// level); the schema needs 4, and the bound keeps every check of the parsed value off deep
/// recursion.
constexpr int max_model_file_depth = 64;

/// Parses and validates model-file JSON text. `source` names it in messages ("model file 'x.json'").
/// @throws InvalidArgument on malformed JSON or a schema violation (the message names the key,
///         the expected and the actual value)
ModelFile parse_model_file(const std::string& json_text, const std::string& source = "model file");

/// Reads and validates a model file.
/// @throws InvalidArgument on an unreadable file, one that is not a regular file or holds more
///         than 64 MiB, malformed JSON (nested deeper than max_model_file_depth, a number that
///         overflows a double) or a schema violation
ModelFile read_model_file(const std::string& path);

}  // namespace directik
