// directik C++ forward-kinematics timing on the same chains and inputs as kdl_bench and
// pin_fk_bench, so the three C++ loops are measured by the same harness (optional; built
// against the source tree when DIRECTIK_SOURCE_DIR has a CMakeLists.txt). The Python
// suite times the same function through the batch call; the ratio of the two is the
// binding overhead.
//
//   directik_fk_bench INPUT OUTPUT
//
// OUTPUT: fk_check K + K rows of 16 numbers (flange at each seed), then fk_ns VALUE.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <vector>

#include "bench_input.hpp"
#include "directik/dh.hpp"
#include "directik/kinematics.hpp"

namespace {

directik::Transform to_transform(const std::array<double, 16>& m) {
  directik::Matrix4 T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = m[4 * r + c];
  return directik::Transform::from_matrix(T);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: directik_fk_bench INPUT OUTPUT\n";
    return 2;
  }
  peer_bench::Input in;
  if (!peer_bench::load_input("directik_fk_bench", argv[1], in)) return 2;
  const int n = in.dof;
  std::vector<directik::DHRow> rows;
  for (const auto& r : in.dh)
    rows.push_back({r.a, r.alpha, r.d, r.theta_offset,
                    r.prismatic ? directik::JointType::Prismatic : directik::JointType::Revolute});
  const Eigen::VectorXd lower = Eigen::Map<const Eigen::VectorXd>(in.lower.data(), n);
  const Eigen::VectorXd upper = Eigen::Map<const Eigen::VectorXd>(in.upper.data(), n);
  const directik::Robot robot = directik::Robot::from_modified_dh(rows, lower, upper, to_transform(in.base),
                                                                   to_transform(in.tool));

  std::FILE* out = std::fopen(argv[2], "w");
  if (!out) return 2;
  std::fprintf(out, "fk_check %zu\n", in.seeds.size());
  for (const auto& s : in.seeds) {
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(s.data(), n);
    const directik::Matrix4 T = robot.fk(q).matrix();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) std::fprintf(out, "%.17g ", T(r, c));
    std::fprintf(out, "\n");
  }

  const std::vector<Eigen::VectorXd> qs = peer_bench::fk_configurations<Eigen::VectorXd>(in);
  double sink = 0.0;
  const long calls = in.fk_calls > 0 ? in.fk_calls : 100000;
  const double best = peer_bench::best_ns_per_call(
      calls, [&](long k) { sink += robot.fk(qs[k & 255]).p(0); });
  if (sink == 1234.5678) std::cerr << "";
  std::fprintf(out, "fk_ns %.6g\n", best);
  std::fclose(out);
  return 0;
}
