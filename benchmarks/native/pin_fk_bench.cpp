// Pinocchio C++ forward-kinematics timing on the same chains as kdl_bench (optional;
// built when Pinocchio's headers are found, e.g. in the PyPI pin wheel). Pinocchio's
// Python API has no batch FK, so this is the C++-side figure directik's FK is compared with.
//
//   pin_fk_bench INPUT OUTPUT
//
// The model: one revolute/prismatic z joint per DH row, placed at base*F_1, F_2, ...
// (F_i = RotX(alpha) TransX(a) RotZ(offset) TransZ(d), Craig modified DH), and the tool as
// a fixed frame on the last joint. Timed: forwardKinematics(model, data, q) followed by
// oMi[n] * tool (the flange pose, what directik's fk returns).
//
// OUTPUT: fk_check K + K rows of 16 numbers (flange at each seed), then fk_ns VALUE.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <vector>

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/kinematics.hpp>

#include "bench_input.hpp"

namespace {

pinocchio::SE3 to_se3(const std::array<double, 16>& m) {
  Eigen::Matrix3d R;
  R << m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10];
  return pinocchio::SE3(R, Eigen::Vector3d(m[3], m[7], m[11]));
}

pinocchio::SE3 craig(const peer_bench::DHRow& r) {
  const pinocchio::SE3 rx(Eigen::AngleAxisd(r.alpha, Eigen::Vector3d::UnitX()).toRotationMatrix(), Eigen::Vector3d::Zero());
  const pinocchio::SE3 tx(Eigen::Matrix3d::Identity(), Eigen::Vector3d(r.a, 0, 0));
  const pinocchio::SE3 rz(Eigen::AngleAxisd(r.theta_offset, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d::Zero());
  const pinocchio::SE3 tz(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, r.d));
  return rx * tx * rz * tz;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: pin_fk_bench INPUT OUTPUT\n";
    return 2;
  }
  peer_bench::Input in;
  if (!peer_bench::load_input("pin_fk_bench", argv[1], in)) return 2;
  const int n = in.dof;
  pinocchio::Model model;
  pinocchio::JointIndex parent = 0;
  for (int i = 0; i < n; ++i) {
    pinocchio::SE3 placement = craig(in.dh[i]);
    if (i == 0) placement = to_se3(in.base) * placement;
    const std::string name = "joint" + std::to_string(i + 1);
    if (in.dh[i].prismatic)
      parent = model.addJoint(parent, pinocchio::JointModelPZ(), placement, name);
    else
      parent = model.addJoint(parent, pinocchio::JointModelRZ(), placement, name);
  }
  const pinocchio::SE3 tool = to_se3(in.tool);
  pinocchio::Data data(model);

  std::FILE* out = std::fopen(argv[2], "w");
  if (!out) return 2;
  std::fprintf(out, "fk_check %zu\n", in.seeds.size());
  for (const auto& s : in.seeds) {
    Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(s.data(), n);
    pinocchio::forwardKinematics(model, data, q);
    const pinocchio::SE3 T = data.oMi[n] * tool;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) std::fprintf(out, "%.17g ", T.rotation()(r, c));
      std::fprintf(out, "%.17g ", T.translation()(r));
    }
    std::fprintf(out, "0 0 0 1\n");
  }

  const std::vector<Eigen::VectorXd> qs = peer_bench::fk_configurations<Eigen::VectorXd>(in);
  double sink = 0.0;
  const long calls = in.fk_calls > 0 ? in.fk_calls : 100000;
  const double best = peer_bench::best_ns_per_call(calls, [&](long k) {
    pinocchio::forwardKinematics(model, data, qs[k & 255]);
    const pinocchio::SE3 T = data.oMi[n] * tool;
    sink += T.translation()(0);
  });
  if (sink == 1234.5678) std::cerr << "";
  std::fprintf(out, "fk_ns %.6g\n", best);
  std::fclose(out);
  return 0;
}
