// The robot-file loaders (URDF, model files) against independent references: the verified DH
// tables in tests/data/robots (the UR5 and Panda URDFs encode the same robots), hand-written
// URDF chains and the inertia rule's boundary.

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <random>
#include <string>

#include "directik/dynamics.hpp"
#include "directik/error.hpp"
#include "directik/kinematics.hpp"
#include "directik/model_file.hpp"
#include "directik/robot.hpp"

using namespace directik;

namespace {

const std::string kData = DIRECTIK_TEST_DATA;

Eigen::VectorXd random_q(const Robot& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    const auto [lo, hi] = m.sample_interval(i);
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// One revolute joint a -> b, with extra XML inside the joint and inside link b.
std::string one_joint(const std::string& joint_extra, const std::string& link_extra = "",
                      const std::string& limit = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>") {
  return "<robot name=\"t\"><link name=\"a\"/><link name=\"b\">" + link_extra +
         "</link><joint name=\"j1\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>" +
         limit + joint_extra + "</joint></robot>";
}

}  // namespace

TEST_CASE("URDF chains match the verified DH tables (UR5, Panda)") {
  struct Case {
    const char *urdf, *table, *base, *tip;
    Transform world_from_dh;
  };
  Transform rotz_pi;
  rotz_pi.R = Vector3(-1, -1, 1).asDiagonal();
  for (const Case& c : {Case{"ur5_robot.urdf", "ur5.json", "base_link", "tool0", rotz_pi},
                        Case{"panda.urdf", "panda.json", "panda_link0", "panda_link8", Transform::identity()}}) {
    const Robot urdf = Robot::from_urdf(kData + "/urdf/" + c.urdf, c.base, c.tip);
    const Robot dh = Robot::from_file(kData + "/robots/" + c.table);
    REQUIRE(urdf.dof() == dh.dof());
    std::mt19937 rng(3);
    for (int k = 0; k < 100; ++k) {
      const Eigen::VectorXd q = random_q(dh, rng);
      const Matrix4 diff = urdf.fk(q).matrix() - (c.world_from_dh * dh.fk(q)).matrix();
      CHECK(diff.cwiseAbs().maxCoeff() < 1e-9);
    }
    CHECK((urdf.lower() - dh.lower()).cwiseAbs().maxCoeff() < 1e-9);
    CHECK((urdf.upper() - dh.upper()).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("URDF: the same text loads from a file path and from XML") {
  std::ifstream in(kData + "/urdf/panda.urdf");
  std::ostringstream text;
  text << in.rdbuf();
  const Robot a = Robot::from_urdf(kData + "/urdf/panda.urdf", "panda_link0", "panda_link8");
  const Robot b = Robot::from_urdf(text.str(), "panda_link0", "panda_link8");
  const Eigen::VectorXd q = a.mid_configuration();
  CHECK((a.fk(q).matrix() - b.fk(q).matrix()).cwiseAbs().maxCoeff() == 0.0);
  CHECK(a.has_inertias());
  CHECK(a.name() == "panda");
}

TEST_CASE("URDF: an empty base_link is the root link, an empty tip_link the one leaf below the base") {
  // w -> a -> b and a -> c: one root, two leaves; the chain w -> a -> b alone has one leaf.
  const std::string joint = R"(<joint name="J" type="revolute"><parent link="P"/><child link="C"/>
      <origin xyz="0.1 0.2 0.3" rpy="0.1 0 0.2"/><axis xyz="0 1 0"/></joint>)";
  auto j = [&](const std::string& name, const std::string& parent, const std::string& child) {
    std::string s = joint;
    s.replace(s.find("\"J\""), 3, "\"" + name + "\"");
    s.replace(s.find("\"P\""), 3, "\"" + parent + "\"");
    s.replace(s.find("\"C\""), 3, "\"" + child + "\"");
    return s;
  };
  const std::string links = R"(<link name="w"/><link name="a"/><link name="b"/>)";
  const std::string chain = "<robot name='t'>" + links + j("j1", "w", "a") + j("j2", "a", "b") + "</robot>";
  const std::string tree = "<robot name='t'>" + links + "<link name='c'/>" + j("j1", "w", "a") + j("j2", "a", "b") +
                           j("j3", "a", "c") + "</robot>";
  const std::string forest = "<robot name='t'>" + links + "<link name='z'/>" + j("j1", "w", "a") +
                             j("j2", "a", "b") + "</robot>";

  const Robot defaulted = Robot::from_urdf(chain);
  const Robot named = Robot::from_urdf(chain, "w", "b");
  REQUIRE(defaulted.dof() == 2);
  const Eigen::Vector2d q(0.4, -1.1);
  CHECK((defaulted.fk(q).matrix() - named.fk(q).matrix()).cwiseAbs().maxCoeff() == 0.0);
  CHECK(Robot::from_urdf(tree, "", "c").links()[1].joint_name == "j3");  // base defaulted, tip given
  CHECK(Robot::from_urdf(forest, "w").dof() == 2);                        // tip defaulted below a given base

  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const std::string two_leaves = message([&] { Robot::from_urdf(tree); });
  CHECK(contains(two_leaves, "expected one leaf link below base 'w' to default tip_link to, got leaves ['b', 'c'] "
                             "(root links ['w']); pass tip_link"));
  CHECK(contains(message([&] { Robot::from_urdf(tree, "a"); }), "got leaves ['b', 'c']"));
  CHECK(contains(message([&] { Robot::from_urdf(chain, "b"); }), "below base 'b' to default tip_link to, got leaves []"));
  CHECK(contains(message([&] { Robot::from_urdf(forest); }),
                 "expected one root link to default base_link to, got roots ['w', 'z']; pass base_link"));
}

TEST_CASE("URDF: refusals name the file, the joint and what was expected") {
  const std::string path = kData + "/urdf/ur5_robot.urdf";
  std::string msg = message_of([&] { Robot::from_urdf(path, "base_link", "no_such_link"); });
  CHECK(contains(msg, "URDF '" + path + "'"));
  CHECK(contains(msg, "expected a link named 'no_such_link', got links ["));
  CHECK(contains(msg, "'wrist_3_link'"));

  msg = message_of([] { Robot::from_urdf("/nonexistent/robot.urdf", "a", "b"); });
  CHECK(contains(msg, "expected a readable file or XML text, got '/nonexistent/robot.urdf'"));

  msg = message_of([] { Robot::from_urdf(one_joint("<mimic joint=\"j0\" multiplier=\"2\" offset=\"0.1\"/>"), "a", "b"); });
  CHECK(contains(msg, "joint 'j1'"));
  CHECK(contains(msg, "<mimic>: expected a master joint named 'j0' in the file, got no joint of that name"));

  msg = message_of([] {
    Robot::from_urdf("<robot name=\"x\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><xacro:include filename=\"arm.xacro\"/>"
              "<link name=\"a\"/></robot>",
              "a", "a");
  });
  CHECK(contains(msg, "got xacro input (<xacro:include>); expand it first: xacro"));
  msg = message_of([] { Robot::from_urdf(one_joint("", "", "<limit lower=\"${-pi}\" upper=\"1\"/>"), "a", "b"); });
  CHECK(contains(msg, "xacro input"));

  msg = message_of([] { Robot::from_urdf("<robot><link name='a'></robot>", "a", "b"); });
  CHECK(contains(msg, "URDF text: expected well-formed XML, got a parse error"));
}

TEST_CASE("URDF: entity declarations and external DTDs are refused before parsing, quickly") {
  std::string laughs = "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [\n <!ENTITY lol \"lol\">\n";
  for (int i = 1; i < 10; ++i) {
    laughs += " <!ENTITY lol" + std::to_string(i) + " \"";
    for (int k = 0; k < 10; ++k) laughs += "&lol" + (i > 1 ? std::to_string(i - 1) : std::string()) + ";";
    laughs += "\">\n";
  }
  laughs += "]>\n<robot name=\"&lol9;\"><link name=\"a\"/></robot>";
  const auto start = std::chrono::steady_clock::now();
  std::string msg = message_of([&] { Robot::from_urdf(laughs, "a", "a"); });
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(1));  // no expansion happened
  CHECK(contains(msg, "expected a URDF without entity declarations"));

  msg = message_of([] {
    Robot::from_urdf("<!DOCTYPE robot [<!ENTITY x SYSTEM \"file:///etc/passwd\">]><robot name=\"&x;\"><link name=\"a\"/></robot>",
              "a", "a");
  });
  CHECK(contains(msg, "entity declarations"));
  msg = message_of([] {
    Robot::from_urdf("<!DOCTYPE robot SYSTEM \"http://example.com/robot.dtd\"><robot><link name=\"a\"/></robot>", "a", "a");
  });
  CHECK(contains(msg, "expected a URDF without an external DTD"));
  // Negative control: a document without DTD declarations but the same structure loads.
  CHECK_NOTHROW(Robot::from_urdf(one_joint(""), "a", "b"));
}

TEST_CASE("URDF: a joint with lower == upper stays a joint, with a warning") {
  std::vector<std::string> warnings;
  const Robot m = Robot::from_urdf(one_joint("", "", "<limit lower=\"0.5\" upper=\"0.5\" effort=\"1\" velocity=\"1\"/>"), "a",
                            "b", &warnings);
  CHECK(m.dof() == 1);
  CHECK(m.lower()[0] == 0.5);
  CHECK(m.upper()[0] == 0.5);
  REQUIRE(warnings.size() == 1);
  CHECK(contains(warnings[0], "joint 'j1': lower == upper == 0.5"));
  warnings.clear();
  // <limit> without lower/upper: both default to 0; the warning says so and names the fix.
  Robot::from_urdf(one_joint("", "", "<limit effort=\"1\" velocity=\"1\"/>"), "a", "b", &warnings);
  REQUIRE(warnings.size() == 1);
  CHECK(contains(warnings[0], "<limit> gives neither lower nor upper"));
  CHECK(contains(warnings[0], "type=\"continuous\""));
  warnings.clear();
  Robot::from_urdf(one_joint(""), "a", "b", &warnings);
  CHECK(warnings.empty());  // negative control
}

TEST_CASE("inertia rule: round-off relative to the body's scale is zero; a negative tensor is not") {
  // icub.urdf's r_hip_2: ixx = iyy = -5.42101e-20, a 0.526 kg point mass 0.03045 m off the frame.
  const std::string icub = "<inertial><origin xyz=\"0 0 0.03045\"/><mass value=\"0.526\"/>"
                           "<inertia ixx=\"-5.42101e-20\" ixy=\"0\" ixz=\"0\" iyy=\"-5.42101e-20\" iyz=\"0\" izz=\"0\"/>"
                           "</inertial>";
  std::vector<std::string> warnings;
  const Robot ok = Robot::from_urdf(one_joint("", icub), "a", "b", &warnings);
  CHECK(warnings.empty());
  CHECK(ok.has_inertias());
  CHECK(ok.inertia_problem().empty());
  DynamicsWorkspace ws(ok);
  Eigen::VectorXd g(1);
  ok.gravity_torque(ws, Eigen::VectorXd::Zero(1), g);
  CHECK(std::isfinite(g[0]));

  // tiago.urdf's base_antenna_left_link: principal moments (-3.5e-8, 3.5e-8, 9.1e-8) for 1e-6 kg.
  const std::string tiago = "<inertial><mass value=\"0.000001\"/><inertia ixx=\"0.00000002371\" "
                            "ixy=\"0.00000006119\" ixz=\"0.00000001179\" iyy=\"0.00000002833\" "
                            "iyz=\"0.00000000774\" izz=\"0.00000003849\"/></inertial>";
  const Robot bad = Robot::from_urdf(one_joint("", tiago), "a", "b", &warnings);
  REQUIRE(warnings.size() == 1);
  CHECK(contains(warnings[0], "joint 'j1' moves (URDF links 'b') is unusable for dynamics"));
  CHECK_FALSE(bad.has_inertias());
  CHECK(contains(bad.inertia_problem(), "inertia of link 1 (joint 'j1'): expected non-negative principal moments"));
  // Kinematics unaffected; dynamics throw MissingData naming the link.
  CHECK(bad.fk(Eigen::VectorXd::Zero(1)).p.allFinite());
  DynamicsWorkspace ws1(bad);
  const std::string msg = message_of([&] { bad.gravity_torque(ws1, Eigen::VectorXd::Zero(1), g); });
  CHECK(contains(msg, "no usable link inertias"));
  CHECK(contains(msg, "link 1 (joint 'j1')"));
  CHECK_THROWS_AS(bad.gravity_torque(ws1, Eigen::VectorXd::Zero(1), g), MissingData);
}

TEST_CASE("URDF: names that are not UTF-8 are refused at load, naming the element") {
  // "\xE9" is Latin-1 e-acute: not UTF-8 on its own; "\xED\xA0\x80" encodes a surrogate, which UTF-8 forbids.
  std::string msg = message_of([] {
    Robot::from_urdf("<robot name=\"t\"><link name=\"a\"/><link name=\"b\"/><joint name=\"caf\xE9\" type=\"revolute\">"
              "<parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/></joint></robot>", "a", "b");
  });
  CHECK(contains(msg, "URDF text: expected UTF-8 names, got a <joint> named 'caf?' whose name is not valid UTF-8"));
  msg = message_of([] { Robot::from_urdf("<robot name=\"r\xED\xA0\x80\"><link name=\"a\"/></robot>", "a", "a"); });
  CHECK(contains(msg, "got a <robot> named 'r\?\?\?'"));
  // What Python's decoder refuses: overlong forms, a code point above U+10FFFF, a cut sequence, a stray
  // continuation byte.
  for (const std::string bad : {"\xC0\xAF", "\xE0\x80\xAF", "\xF4\x90\x80\x80", "\xE2\x82", "\x80"}) {
    msg = message_of([&] { Robot::from_urdf("<robot name=\"" + bad + "\"><link name=\"a\"/></robot>", "a", "a"); });
    CHECK(contains(msg, "expected UTF-8 names, got a <robot> named"));
  }
  // A link off the chain is refused too: the file is not UTF-8, whichever chain is asked for.
  msg = message_of([] {
    Robot::from_urdf("<robot name=\"t\"><link name=\"a\"/><link name=\"\xFF\"/><link name=\"b\"/><joint name=\"j1\" "
              "type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>", "a", "b");
  });
  CHECK(contains(msg, "got a <link> named '?'"));
  // Negative control: UTF-8 names (e-acute as C3 A9, a 4-byte emoji) load and come back byte for byte.
  const Robot ok = Robot::from_urdf("<robot name=\"r\xF0\x9F\xA4\x96\"><link name=\"a\"/><link name=\"b\"/>"
                             "<joint name=\"caf\xC3\xA9\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>"
                             "</joint></robot>", "a", "b");
  CHECK(ok.name() == "r\xF0\x9F\xA4\x96");
  CHECK(ok.links()[0].joint_name == "caf\xC3\xA9");
}

TEST_CASE("URDF masses: a negative mass is refused, and does not cancel a positive one across a fixed joint") {
  auto point = [](const std::string& mass) {
    return "<inertial><origin xyz=\"0.1 0 0\"/><mass value=\"" + mass +
           "\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial>";
  };
  auto pair = [&](const std::string& mb, const std::string& mc) {
    return "<robot name=\"t\"><link name=\"a\"/><link name=\"b\">" + point(mb) + "</link><link name=\"c\">" +
           point(mc) + "</link><joint name=\"j1\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>"
           "</joint><joint name=\"f\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint></robot>";
  };
  for (const auto& [mb, mc] : {std::pair<std::string, std::string>{"-1", "0"}, {"1", "-1"}, {"-1", "1"}}) {
    std::vector<std::string> warnings;
    const Robot m = Robot::from_urdf(pair(mb, mc), "a", "c", &warnings);
    REQUIRE(warnings.size() == 1);
    CHECK(contains(warnings[0], "(URDF links 'b', 'c') is unusable for dynamics: expected mass >= 0, got -1 kg"));
    CHECK_FALSE(m.has_inertias());
    CHECK(contains(m.inertia_problem(), "inertia of link 1 (joint 'j1'): expected mass >= 0, got -1 kg"));
  }
  std::vector<std::string> warnings;
  const Robot ok = Robot::from_urdf(pair("1", "2"), "a", "c", &warnings);  // negative control
  CHECK(warnings.empty());
  REQUIRE(ok.has_inertias());
  CHECK(ok.inertias()[0].mass == 3.0);
}

TEST_CASE("inertia rule: a scale that overflows (com = 1e308) is unusable") {
  Inertia I;
  I.mass = 1.0;
  I.com = Vector3(1e308, 0.0, 0.0);
  I.inertia_com = Matrix3::Identity() * 0.01;
  CHECK(contains(detail::inertia_problem(I), "expected an inertia scale max(|principal moment|, m |com|^2) that is "
                                             "finite, got an overflow"));
  I.com = Vector3(1e3, 0.0, 0.0);  // negative control: far, but m |com|^2 = 1e6 is finite
  CHECK(detail::inertia_problem(I).empty());
}

TEST_CASE("inertia rule boundary: tolerance 1e-9 of the scale") {
  Inertia I;
  I.mass = 1.0;
  I.inertia_com = Vector3(1.0, 1.0, -0.5e-9).asDiagonal();
  CHECK(detail::inertia_problem(I).empty());
  I.inertia_com = Vector3(1.0, 1.0, -2e-9).asDiagonal();
  CHECK(contains(detail::inertia_problem(I), "expected non-negative principal moments"));
  I.inertia_com = Vector3(1.0, 1.0, 1.0).asDiagonal();
  I.mass = -1e-12;
  CHECK(contains(detail::inertia_problem(I), "expected mass >= 0"));
  I.mass = 1.0;
  I.inertia_com(0, 1) = 1e-6;  // asymmetric
  CHECK(contains(detail::inertia_problem(I), "expected a symmetric 3x3 inertia"));
  // Axis-only (rotor) inertias break the triangle inequality and stay usable (the PUMA's link 1).
  I.inertia_com = Vector3(0.0, 0.0, 0.35).asDiagonal();
  I.mass = 0.0;
  CHECK(detail::inertia_problem(I).empty());
}

TEST_CASE("model files: the C++ reader validates the schema, naming key and values") {
  const Robot puma = Robot::from_file(kData + "/robots/puma560.json");
  CHECK(puma.dof() == 6);
  CHECK(puma.has_inertias());
  std::string msg = message_of([] { parse_model_file("{ not json", "m.json"); });
  CHECK(contains(msg, "m.json: expected valid JSON"));
  msg = message_of([] { parse_model_file(R"({"name": "x"})", "m.json"); });
  CHECK(contains(msg, "m.json: expected key 'dh', got ['name']"));
  msg = message_of([] {
    parse_model_file(R"({"dh": [{"a": 0, "alpha": 0, "d": 0, "theta_offset": 0}], "joint_limits": {"lower": [0, 1], "upper": [1]}})",
                     "m.json");
  });
  CHECK(contains(msg, "joint_limits.lower: expected shape (1,), got (2,)"));
  msg = message_of([] { parse_model_file(R"({"dh": [{"a": 0, "alpha": 0, "d": 0, "theta_offset": 0, "type": "X"}]})"); });
  CHECK(contains(msg, "expected joint type 'R' or 'P', got \"X\""));
  msg = message_of([] { read_model_file("/nonexistent.json"); });
  CHECK(contains(msg, "expected a readable file, got '/nonexistent.json'"));
}

TEST_CASE("model files: nesting depth, number overflow and non-regular files are refused") {
  const std::string head = R"({"dh": [{"a": 0, "alpha": 0, "d": 0.3, "theta_offset": 0}], "gravity": )";
  auto nested = [&head](int depth) { return head + std::string(depth, '[') + "0" + std::string(depth, ']') + "}"; };
  // The top-level object is one level: 63 arrays reach the limit and fail only the shape check.
  CHECK(contains(message_of([&] { parse_model_file(nested(max_model_file_depth - 1), "m.json"); }),
                 "m.json gravity: expected"));
  for (int depth : {max_model_file_depth, 60000}) {
    CHECK(contains(message_of([&] { parse_model_file(nested(depth), "m.json"); }),
                   "m.json: expected a nesting depth of at most 64"));
  }
  CHECK(contains(message_of([&] { parse_model_file(head + "[0, 0, 1e999]}", "m.json"); }), "m.json: expected valid JSON"));
  CHECK(contains(message_of([] { read_model_file("/dev/zero"); }), "expected a regular file, got '/dev/zero'"));
  CHECK(contains(message_of([] { Robot::from_urdf("/dev/zero", "a", "b"); }), "expected a regular file, got '/dev/zero'"));
}
