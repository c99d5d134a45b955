// Baseline timing of Pinocchio's C++ dynamics algorithms, for comparison with
// `rmc bench --json`. Not part of CI; built and run by run.sh (see README.md).
//
// Usage: bench URDF [--states N] [--repeats R] [--calls C] [--seed S]
//                   [--lock JOINT]... [--no-default-lock]
//
// For each algorithm: warm up, then R repeats of C calls cycling through N
// random states prepared beforehand; prints the median ns per call as JSON.
// By default the joints panda_finger_joint1/2 are locked at 0 when present
// (pinocchio::buildReducedModel), giving the 7-DOF Panda arm.

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/regressor.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#ifndef RMC_PIN_BUILD_FLAGS
#define RMC_PIN_BUILD_FLAGS "unknown"
#endif

namespace
{

  // Forces the compiler to assume `p`'s memory is read and written here, so
  // that results stored through it can not be optimized away.
  inline void clobber(const void * p)
  {
    asm volatile("" : : "g"(p) : "memory");
  }

  struct State
  {
    Eigen::VectorXd q, v, a, tau;
  };

  struct Result
  {
    std::string key;
    double median_ns;
    double min_ns;
    double max_ns;
  };

  std::string json_escape(const std::string & s)
  {
    std::string out;
    for (char c : s)
    {
      if (c == '"' || c == '\\')
      {
        out += '\\';
        out += c;
      }
      else if (static_cast<unsigned char>(c) < 0x20)
        out += ' ';
      else
        out += c;
    }
    return out;
  }

  [[noreturn]] void usage(const char * argv0)
  {
    std::fprintf(
      stderr,
      "usage: %s URDF [--states N] [--repeats R] [--calls C] [--seed S] [--lock JOINT]... "
      "[--no-default-lock]\n",
      argv0);
    std::exit(2);
  }

} // namespace

int main(int argc, char ** argv)
{
  if (argc < 2)
    usage(argv[0]);
  std::string urdf = argv[1];
  std::size_t n_states = 1000;
  int repeats = 7;
  long calls = 200000;
  unsigned long seed = 20261214;
  bool default_lock = true;
  std::vector<std::string> lock_names;
  for (int i = 2; i < argc; ++i)
  {
    std::string arg = argv[i];
    auto next = [&]() -> const char * {
      if (i + 1 >= argc)
        usage(argv[0]);
      return argv[++i];
    };
    if (arg == "--states")
      n_states = std::strtoul(next(), nullptr, 10);
    else if (arg == "--repeats")
      repeats = std::atoi(next());
    else if (arg == "--calls")
      calls = std::atol(next());
    else if (arg == "--seed")
      seed = std::strtoul(next(), nullptr, 10);
    else if (arg == "--lock")
      lock_names.push_back(next());
    else if (arg == "--no-default-lock")
      default_lock = false;
    else
      usage(argv[0]);
  }
  if (n_states == 0 || repeats <= 0 || calls <= 0)
    usage(argv[0]);

  pinocchio::Model full;
  pinocchio::urdf::buildModel(urdf, full);

  if (default_lock)
    for (const char * name : {"panda_finger_joint1", "panda_finger_joint2"})
      if (full.existJointName(name))
        lock_names.push_back(name);

  std::vector<pinocchio::JointIndex> to_lock;
  for (const auto & name : lock_names)
  {
    if (!full.existJointName(name))
    {
      std::fprintf(stderr, "no joint named %s in %s\n", name.c_str(), urdf.c_str());
      return 1;
    }
    to_lock.push_back(full.getJointId(name));
  }
  // Locked joints are fixed at 0 (the "fingers locked at 0" Panda).
  const Eigen::VectorXd q_ref = Eigen::VectorXd::Zero(full.nq);
  pinocchio::Model model =
    to_lock.empty() ? full : pinocchio::buildReducedModel(full, to_lock, q_ref);
  pinocchio::Data data(model);

  if (model.nq != model.nv)
  {
    std::fprintf(stderr, "nq (%d) != nv (%d): only revolute/prismatic chains supported\n",
                 model.nq, model.nv);
    return 1;
  }

  // Random states within the joint limits, prepared before any timing.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<State> states(n_states);
  for (auto & s : states)
  {
    s.q.resize(model.nq);
    s.v.resize(model.nv);
    s.a.resize(model.nv);
    for (int j = 0; j < model.nq; ++j)
    {
      const double lo = model.lowerPositionLimit[j], hi = model.upperPositionLimit[j];
      s.q[j] = lo + (hi - lo) * unit(rng);
    }
    for (int j = 0; j < model.nv; ++j)
      s.v[j] = -2.0 + 4.0 * unit(rng);
    for (int j = 0; j < model.nv; ++j)
      s.a[j] = -2.0 + 4.0 * unit(rng);
    s.tau = pinocchio::rnea(model, data, s.q, s.v, s.a);
  }

  const int nv = model.nv;
  double checksum = 0.0;
  std::vector<Result> results;

  // Runs `body(state, k)` (a distinct lambda type per algorithm, so the call
  // is inlined into its own loop) cycling through the states; `body` returns
  // one element of the result, varying with k, accumulated into the checksum.
  auto run = [&](const char * key, auto && body) {
    auto loop = [&](long n) {
      double acc = 0.0;
      std::size_t idx = 0;
      for (long k = 0; k < n; ++k)
      {
        acc += body(states[idx], k);
        if (++idx == n_states)
          idx = 0;
      }
      return acc;
    };
    checksum += loop(std::max<long>(calls / 10, 1000)); // warm-up
    std::vector<double> per_call(repeats);
    for (int r = 0; r < repeats; ++r)
    {
      const auto t0 = std::chrono::steady_clock::now();
      checksum += loop(calls);
      const auto t1 = std::chrono::steady_clock::now();
      per_call[r] = std::chrono::duration<double, std::nano>(t1 - t0).count() / double(calls);
    }
    std::vector<double> sorted = per_call;
    std::sort(sorted.begin(), sorted.end());
    const double median = (repeats % 2)
                            ? sorted[repeats / 2]
                            : 0.5 * (sorted[repeats / 2 - 1] + sorted[repeats / 2]);
    results.push_back({key, median, sorted.front(), sorted.back()});
    std::fprintf(
      stderr, "%-14s median %8.1f ns  min %8.1f  max %8.1f\n", key, median, sorted.front(),
      sorted.back());
  };

  run("rnea_ns", [&](const State & s, long k) {
    const Eigen::VectorXd & tau = pinocchio::rnea(model, data, s.q, s.v, s.a);
    clobber(tau.data());
    return tau[k % nv];
  });
  run("crba_ns", [&](const State & s, long k) {
    // Default convention; only the upper triangle of data.M is filled.
    const Eigen::MatrixXd & M = pinocchio::crba(model, data, s.q);
    clobber(M.data());
    const int j = int(k % nv);
    return M(0, j) + M(j, nv - 1);
  });
  run("gravity_ns", [&](const State & s, long k) {
    const Eigen::VectorXd & g = pinocchio::computeGeneralizedGravity(model, data, s.q);
    clobber(g.data());
    return g[k % nv];
  });
  run("nle_ns", [&](const State & s, long k) {
    const Eigen::VectorXd & nle = pinocchio::nonLinearEffects(model, data, s.q, s.v);
    clobber(nle.data());
    return nle[k % nv];
  });
  run("aba_ns", [&](const State & s, long k) {
    const Eigen::VectorXd & ddq = pinocchio::aba(model, data, s.q, s.v, s.tau);
    clobber(ddq.data());
    return ddq[k % nv];
  });
  run("coriolis_ns", [&](const State & s, long k) {
    const Eigen::MatrixXd & C = pinocchio::computeCoriolisMatrix(model, data, s.q, s.v);
    clobber(C.data());
    const int j = int(k % nv);
    return C(j, (j + 1) % nv);
  });
  run("regressor_ns", [&](const State & s, long k) {
    const Eigen::MatrixXd & Y =
      pinocchio::computeJointTorqueRegressor(model, data, s.q, s.v, s.a);
    clobber(Y.data());
    return Y(k % nv, (k * 7) % Y.cols());
  });
  // Extras (not printed by `rmc bench`): the WORLD-convention variants.
  run("aba_world_ns", [&](const State & s, long k) {
    const Eigen::VectorXd & ddq =
      pinocchio::aba(model, data, s.q, s.v, s.tau, pinocchio::Convention::WORLD);
    clobber(ddq.data());
    return ddq[k % nv];
  });
  run("crba_world_ns", [&](const State & s, long k) {
    const Eigen::MatrixXd & M =
      pinocchio::crba(model, data, s.q, pinocchio::Convention::WORLD);
    clobber(M.data());
    const int j = int(k % nv);
    return M(0, j) + M(j, nv - 1);
  });

  // Sanity: ABA must invert RNEA on the prepared states.
  double max_err = 0.0;
  for (std::size_t i = 0; i < std::min<std::size_t>(n_states, 100); ++i)
  {
    const auto & s = states[i];
    const Eigen::VectorXd & ddq = pinocchio::aba(model, data, s.q, s.v, s.tau);
    max_err = std::max(max_err, (ddq - s.a).cwiseAbs().maxCoeff());
  }

  std::string robot = model.name.empty() ? full.name : model.name;
  std::printf("{");
  for (const auto & r : results)
    std::printf("\"%s\": %.2f, ", r.key.c_str(), r.median_ns);
  std::printf("\"min_ns\": {");
  for (std::size_t i = 0; i < results.size(); ++i)
    std::printf(
      "%s\"%s\": %.2f", i ? ", " : "", results[i].key.c_str(), results[i].min_ns);
  std::printf("}, ");
  std::printf("\"pinocchio_version\": \"%s\", ", PINOCCHIO_VERSION);
#ifdef PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
  std::printf("\"pinocchio_code\": \"wheel library (precompiled instantiations)\", ");
#else
  std::printf("\"pinocchio_code\": \"header-only (compiled in this binary)\", ");
#endif
  std::printf("\"compiler\": \"%s\", ", json_escape(__VERSION__).c_str());
  std::printf("\"flags\": \"%s\", ", json_escape(RMC_PIN_BUILD_FLAGS).c_str());
  std::printf("\"urdf\": \"%s\", ", json_escape(urdf).c_str());
  std::printf("\"robot\": \"%s\", ", json_escape(robot).c_str());
  std::printf("\"locked_joints\": [");
  for (std::size_t i = 0; i < lock_names.size(); ++i)
    std::printf("%s\"%s\"", i ? ", " : "", json_escape(lock_names[i]).c_str());
  std::printf("], ");
  std::printf("\"nq\": %d, \"nv\": %d, ", model.nq, model.nv);
  std::printf(
    "\"states\": %zu, \"repeats\": %d, \"calls_per_repeat\": %ld, \"seed\": %lu, ", n_states,
    repeats, calls, seed);
  std::printf("\"aba_rnea_max_err\": %.3g, \"checksum\": %.17g}\n", max_err, checksum);
  return max_err < 1e-6 ? 0 : 1;
}
