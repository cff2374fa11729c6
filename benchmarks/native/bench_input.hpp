// Reader for the plain-text benchmark input written by benchmarks/peers/native.py
// (write_bench_input). Format, whitespace separated, '#' starts a comment line:
//
//   directik-peer-bench 1
//   dof N
//   base  16 numbers (row-major 4x4, world_T_frame0)
//   tool  16 numbers (row-major 4x4, frame_n_T_flange)
//   dh    N rows: a_{i-1} alpha_{i-1} d_i theta_offset_i R|P   (Craig modified DH)
//   lower N numbers   (inf / -inf for continuous joints)
//   upper N numbers
//   tolerance  eps          (per pose-error component, m / rad)
//   time_limit seconds      (per solve)
//   fk_calls   M            (calls in the timed FK loop)
//   targets K
//   K rows: 16 numbers (target pose, row-major) then N numbers (seed)
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace peer_bench {

struct DHRow {
  double a, alpha, d, theta_offset;
  bool prismatic;
};

struct Input {
  int dof = 0;
  std::array<double, 16> base{}, tool{};
  std::vector<DHRow> dh;
  std::vector<double> lower, upper;
  double tolerance = 1e-5;
  double time_limit = 5e-3;
  long fk_calls = 100000;
  std::vector<std::array<double, 16>> targets;
  std::vector<std::vector<double>> seeds;
};

class Tokens {
 public:
  explicit Tokens(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw std::runtime_error("cannot open input file " + path);
    std::string line;
    while (std::getline(f, line)) {
      if (!line.empty() && line[0] == '#') continue;
      std::istringstream ls(line);
      std::string tok;
      while (ls >> tok) tokens_.push_back(tok);
    }
  }
  std::string word() {
    if (pos_ >= tokens_.size()) throw std::runtime_error("input file ended early");
    return tokens_[pos_++];
  }
  void expect(const std::string& key) {
    const std::string got = word();
    if (got != key) throw std::runtime_error("input file: expected '" + key + "', got '" + got + "'");
  }
  double number() {
    const std::string tok = word();
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);  // strtod accepts inf/-inf
    if (end == tok.c_str() || *end != '\0') throw std::runtime_error("input file: expected a number, got '" + tok + "'");
    return v;
  }

 private:
  std::vector<std::string> tokens_;
  std::size_t pos_ = 0;
};

inline Input read_input(const std::string& path) {
  Tokens t(path);
  Input in;
  t.expect("directik-peer-bench");
  if (t.number() != 1) throw std::runtime_error("input file: expected format version 1");
  t.expect("dof");
  in.dof = static_cast<int>(t.number());
  if (in.dof < 1) throw std::runtime_error("input file: expected dof >= 1");
  t.expect("base");
  for (double& v : in.base) v = t.number();
  t.expect("tool");
  for (double& v : in.tool) v = t.number();
  t.expect("dh");
  for (int i = 0; i < in.dof; ++i) {
    DHRow r{};
    r.a = t.number();
    r.alpha = t.number();
    r.d = t.number();
    r.theta_offset = t.number();
    const std::string kind = t.word();
    if (kind != "R" && kind != "P") throw std::runtime_error("input file: expected joint type R or P, got " + kind);
    r.prismatic = kind == "P";
    in.dh.push_back(r);
  }
  t.expect("lower");
  for (int i = 0; i < in.dof; ++i) in.lower.push_back(t.number());
  t.expect("upper");
  for (int i = 0; i < in.dof; ++i) in.upper.push_back(t.number());
  t.expect("tolerance");
  in.tolerance = t.number();
  t.expect("time_limit");
  in.time_limit = t.number();
  t.expect("fk_calls");
  in.fk_calls = static_cast<long>(t.number());
  t.expect("targets");
  const long k = static_cast<long>(t.number());
  for (long j = 0; j < k; ++j) {
    std::array<double, 16> T{};
    for (double& v : T) v = t.number();
    std::vector<double> q(in.dof);
    for (double& v : q) v = t.number();
    in.targets.push_back(T);
    in.seeds.push_back(q);
  }
  return in;
}

/// Reads the input file at `path` for the program `program`: true, or false after printing
/// "<program>: <why>" (the caller exits with status 2).
inline bool load_input(const char* program, const char* path, Input& in) {
  try {
    in = read_input(path);
    return true;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return false;
  }
}

/// Sampling range of joint i: its limits, or [-pi, pi] for a continuous joint
/// (the protocol's finite_limits).
inline void finite_range(const Input& in, int i, double& lo, double& hi) {
  constexpr double pi = 3.14159265358979323846;
  lo = std::isfinite(in.lower[i]) ? in.lower[i] : -pi;
  hi = std::isfinite(in.upper[i]) ? in.upper[i] : pi;
}

/// The 256 joint vectors every timed FK loop cycles over (same seed, same values in each
/// program, so directik, KDL and Pinocchio time identical inputs); Q is any type with
/// Q(n) and q(i) indexing (Eigen::VectorXd, KDL::JntArray).
template <class Q>
std::vector<Q> fk_configurations(const Input& in) {
  std::vector<Q> qs;
  std::mt19937_64 rng(12345);
  for (int k = 0; k < 256; ++k) {
    Q q(in.dof);
    for (int i = 0; i < in.dof; ++i) {
      double lo, hi;
      finite_range(in, i, lo, hi);
      q(i) = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    qs.push_back(q);
  }
  return qs;
}

/// Best ns per call of `call(k)` over short timed blocks of `block` calls, `total` calls in
/// all (at least 5 blocks). Short blocks, best taken: on a shared box a long block almost
/// always contains a preemption, so every FK loop (directik, KDL, Pinocchio) uses this.
template <class Call>
double best_ns_per_call(long total, Call&& call, long block = 10000) {
  const long blocks = std::max(5L, total / block);
  for (long k = 0; k < block; ++k) call(k);  // warm-up
  double best = 1e300;
  for (long b = 0; b < blocks; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < block; ++k) call(k);
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / block;
    best = std::min(best, ns);
  }
  return best;
}

}  // namespace peer_bench
