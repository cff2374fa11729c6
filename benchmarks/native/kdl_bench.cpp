// KDL peer benchmark: ChainFkSolverPos_recursive timing and the ChainIkSolverPos_NR_JL /
// ChainIkSolverPos_LMA position solvers on the peer protocol's targets (directik.protocol).
//
//   kdl_bench INPUT OUTPUT [--solvers nr_jl,lma,nr_jl_rr,lma_rr]
//
// INPUT is written by benchmarks/peers/native.py (format in bench_input.hpp). Two readings of
// each solver, as in TRAC-IK's comparison (its "KDL" and "KDL-RR" columns):
//   nr_jl, lma        from the given seed only. NR_JL iterates until it converges or the
//                     time limit passes (one iteration per call from its last iterate,
//                     so the deadline is checked after each); LMA makes one CartToJnt call with
//                     KDL's default 500 iterations.
//   nr_jl_rr, lma_rr  with random restarts: after a start's iteration budget (100) without
//                     convergence, restart from a random configuration within limits
//                     (deterministic per target) while the time limit has not passed.
// The success test is applied by Python (protocol.is_success) to the written joint
// vectors, never taken from KDL's return code.
//
// OUTPUT (text):
//   fk_check K          then K rows of 16 numbers: FK at each seed (for a cross-check)
//   fk_ns VALUE         ns per ChainFkSolverPos_recursive::JntToCart call (0: not timed)
//   solver NAME K       then K rows: elapsed_s kdl_rc starts q_1..q_n
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <sstream>
#include <random>
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/frames.hpp>

#include "bench_input.hpp"

namespace {

using Clock = std::chrono::steady_clock;

KDL::Frame to_frame(const std::array<double, 16>& m) {
  return KDL::Frame(KDL::Rotation(m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]),
                    KDL::Vector(m[3], m[7], m[11]));
}

// Flange = base * F_1 * J_1(q_1) * F_2 * J_2(q_2) ... F_n * J_n(q_n) * tool with
// F_i = DH_Craig1989(a_{i-1}, alpha_{i-1}, d_i, theta_offset_i): RotZ(q) and TransZ(q)
// commute with RotZ(offset) TransZ(d), so Craig's A_i = F_i * J_i(q_i). A KDL segment is
// "joint, then f_tip", hence segment i carries joint i and F_{i+1} (the last one the tool).
KDL::Chain make_chain(const peer_bench::Input& in) {
  KDL::Chain chain;
  std::vector<KDL::Frame> F;
  for (const auto& r : in.dh) F.push_back(KDL::Frame::DH_Craig1989(r.a, r.alpha, r.d, r.theta_offset));
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), to_frame(in.base) * F[0]));
  for (int i = 0; i < in.dof; ++i) {
    const KDL::Joint joint(in.dh[i].prismatic ? KDL::Joint::TransZ : KDL::Joint::RotZ);
    const KDL::Frame tip = i + 1 < in.dof ? F[i + 1] : to_frame(in.tool);
    chain.addSegment(KDL::Segment(joint, tip));
  }
  return chain;
}

void write_frame(std::FILE* out, const KDL::Frame& f) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) std::fprintf(out, "%.17g ", f.M(r, c));
    std::fprintf(out, "%.17g ", f.p(r));
  }
  std::fprintf(out, "0 0 0 1\n");
}

double fk_ns(const peer_bench::Input& in, KDL::ChainFkSolverPos_recursive& fk) {
  // Cycle over the seeds (or random configurations) so the branch predictor and sin/cos
  // see realistic inputs; keep a sink so the loop is not optimised away.
  const std::vector<KDL::JntArray> qs = peer_bench::fk_configurations<KDL::JntArray>(in);
  KDL::Frame f;
  double sink = 0.0;
  const double best = peer_bench::best_ns_per_call(in.fk_calls, [&](long k) {
    fk.JntToCart(qs[k & 255], f);
    sink += f.p.x();
  });
  if (sink == 1234.5678) std::cerr << "";  // keep sink alive
  return best;
}

struct SolveResult {
  double elapsed_s;
  int rc;
  int starts;
  KDL::JntArray q;
};

template <class Attempt>
SolveResult timed_solve(const peer_bench::Input& in, std::size_t target_index, bool restart, Attempt&& attempt) {
  const int n = in.dof;
  KDL::JntArray q_start(n), q_out(n);
  for (int i = 0; i < n; ++i) q_start(i) = in.seeds[target_index][i];
  std::mt19937_64 rng(0x9E3779B97F4A7C15ull ^ target_index);
  const KDL::Frame goal = to_frame(in.targets[target_index]);
  const auto t0 = Clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(in.time_limit));
  int rc = -1;
  int starts = 0;
  while (true) {
    ++starts;
    rc = attempt(q_start, goal, q_out, deadline);
    if (rc >= 0 || !restart || Clock::now() >= deadline) break;
    for (int i = 0; i < n; ++i) {
      double lo, hi;
      peer_bench::finite_range(in, i, lo, hi);
      q_start(i) = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  return {elapsed, rc, starts, q_out};
}

void write_results(std::FILE* out, const char* name, const std::vector<SolveResult>& results) {
  std::fprintf(out, "solver %s %zu\n", name, results.size());
  for (const auto& r : results) {
    std::fprintf(out, "%.9g %d %d", r.elapsed_s, r.rc, r.starts);
    for (unsigned i = 0; i < r.q.rows(); ++i) std::fprintf(out, " %.17g", r.q(i));
    std::fprintf(out, "\n");
  }
}

// LMA ignores joint limits: bring revolute angles into them by whole turns where possible;
// a solution still outside them is a failed start.
int wrap_into_limits(const peer_bench::Input& in, const KDL::JntArray& q_min, const KDL::JntArray& q_max,
                     KDL::JntArray& q, int rc) {
  constexpr double two_pi = 6.28318530717958647692;
  for (int i = 0; i < in.dof; ++i) {
    if (!in.dh[i].prismatic) {
      while (q(i) > q_max(i) && q(i) - two_pi >= q_min(i)) q(i) -= two_pi;
      while (q(i) < q_min(i) && q(i) + two_pi <= q_max(i)) q(i) += two_pi;
    }
    if (q(i) < q_min(i) || q(i) > q_max(i)) return rc >= 0 ? -100 : rc;
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: kdl_bench INPUT OUTPUT [--solvers nr_jl,lma,nr_jl_rr,lma_rr]\n";
    return 2;
  }
  std::vector<std::string> solvers = {"nr_jl", "lma", "nr_jl_rr", "lma_rr"};
  for (int a = 3; a < argc; ++a) {
    if (std::strcmp(argv[a], "--solvers") == 0 && a + 1 < argc) {
      solvers.clear();
      std::istringstream list(argv[++a]);
      for (std::string name; std::getline(list, name, ',');)
        if (!name.empty() && name != "none") solvers.push_back(name);
    } else {
      std::cerr << "kdl_bench: unknown argument " << argv[a] << "\n";
      return 2;
    }
  }
  for (const auto& name : solvers) {
    if (name != "nr_jl" && name != "lma" && name != "nr_jl_rr" && name != "lma_rr") {
      std::cerr << "kdl_bench: unknown solver " << name << " (expected nr_jl, lma, nr_jl_rr, lma_rr)\n";
      return 2;
    }
  }
  peer_bench::Input in;
  if (!peer_bench::load_input("kdl_bench", argv[1], in)) return 2;
  std::FILE* out = std::fopen(argv[2], "w");
  if (!out) {
    std::cerr << "kdl_bench: cannot write " << argv[2] << "\n";
    return 2;
  }
  const int n = in.dof;
  const KDL::Chain chain = make_chain(in);
  KDL::ChainFkSolverPos_recursive fk(chain);

  std::fprintf(out, "fk_check %zu\n", in.seeds.size());
  for (const auto& s : in.seeds) {
    KDL::JntArray q(n);
    for (int i = 0; i < n; ++i) q(i) = s[i];
    KDL::Frame f;
    fk.JntToCart(q, f);
    write_frame(out, f);
  }
  std::fprintf(out, "fk_ns %.6g\n", in.fk_calls > 0 ? fk_ns(in, fk) : 0.0);
  std::fflush(out);

  // KDL wants finite limits; a continuous joint gets a huge range.
  KDL::JntArray q_min(n), q_max(n);
  for (int i = 0; i < n; ++i) {
    q_min(i) = std::isfinite(in.lower[i]) ? in.lower[i] : -1e10;
    q_max(i) = std::isfinite(in.upper[i]) ? in.upper[i] : 1e10;
  }

  // NR_JL: eps = the tolerance on every twist component (KDL::Equal is per component).
  // One iteration per call, so the deadline is checked after every iteration; NR_JL's
  // state is q alone, so successive calls continue exactly.
  constexpr unsigned chunk = 1, per_start = 100;
  KDL::ChainIkSolverVel_pinv vel(chain);
  KDL::ChainIkSolverPos_NR_JL nr_jl(chain, q_min, q_max, fk, vel, chunk, in.tolerance);
  // LMA: unit task-space weights, so |weighted error| < eps implies every component below
  // the tolerance (KDL's default weights rotation by 0.01, which accepts ~1e-3 rad).
  Eigen::Matrix<double, 6, 1> L;
  L.setOnes();
  KDL::ChainIkSolverPos_LMA lma_plain(chain, L, in.tolerance, 500);
  KDL::ChainIkSolverPos_LMA lma_start(chain, L, in.tolerance, per_start);

  for (const auto& name : solvers) {
    const bool restart = name.size() > 3 && name.compare(name.size() - 3, 3, "_rr") == 0;
    const bool is_lma = name.compare(0, 3, "lma") == 0;
    std::vector<SolveResult> results;
    for (std::size_t k = 0; k < in.targets.size(); ++k) {
      if (is_lma) {
        KDL::ChainIkSolverPos_LMA& ik = restart ? lma_start : lma_plain;
        results.push_back(timed_solve(in, k, restart, [&](const KDL::JntArray& q0, const KDL::Frame& goal,
                                                           KDL::JntArray& q_out, Clock::time_point) {
          return wrap_into_limits(in, q_min, q_max, q_out, ik.CartToJnt(q0, goal, q_out));
        }));
      } else {
        const unsigned budget = restart ? per_start : std::numeric_limits<unsigned>::max();
        results.push_back(timed_solve(in, k, restart, [&](const KDL::JntArray& q0, const KDL::Frame& goal,
                                                           KDL::JntArray& q_out, Clock::time_point deadline) {
          KDL::JntArray q = q0;
          int rc = -1;
          for (unsigned done = 0; done < budget; done += chunk) {
            rc = nr_jl.CartToJnt(q, goal, q_out);
            if (rc >= 0 || Clock::now() >= deadline) break;
            q = q_out;
          }
          return rc;
        }));
      }
    }
    write_results(out, ("kdl_" + name).c_str(), results);
    std::fflush(out);
  }
  std::fclose(out);
  return 0;
}
