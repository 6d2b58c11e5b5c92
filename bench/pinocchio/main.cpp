// pinocchio_bench: our RNEA and CRBA against Pinocchio's on the same 57-DOF
// human and the same pool of states, in one run of one binary, after checking
// that both give the same torques (and the same joint-space inertia).
// Built only by tools/pinocchio_bench.sh.
//
//   pinocchio_bench [--check-only] [Google Benchmark flags]
// Without flags it runs 15 randomly interleaved repetitions of each benchmark
// (the machine is shared: interleaving spreads noise over both sides alike)
// and prints the ratios ours / Pinocchio of the median CPU times.
#include <benchmark/benchmark.h>

#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "dynamics/mass_matrix.hpp"
#include "dynamics/rnea.hpp"
#include "pinocchio_model.hpp"

namespace pdtrack::bench {
namespace {

struct Shared {
  Model model = default_human();
  std::vector<DynamicsInput> inputs = realistic_inputs(model, pool_size);
  pinocchio::Model pmodel = pin::to_pinocchio(model);
  std::vector<pin::PinocchioInput> pinputs;
  Shared() {
    for (const DynamicsInput& in : inputs) pinputs.push_back(pin::to_pinocchio(model, in.state, in.qddot));
  }
};

// Same torques on every pool input (absolute, N and N m: torques reach ~1e3),
// and the same joint-joint block of H (the root block's coordinates differ).
bool check(const Shared& sh) {
  const Model& m = sh.model;
  const auto dof = static_cast<size_t>(m.dof());
  RneaWorkspace rws(m);
  MassMatrixWorkspace mws(m);
  pinocchio::Data data(sh.pmodel);
  std::vector<double> tau(dof), tau_pin(dof), H(dof * dof);
  double worst_tau = 0, largest_tau = 0, worst_h = 0;
  for (size_t k = 0; k < sh.inputs.size(); ++k) {
    const DynamicsInput& in = sh.inputs[k];
    const pin::PinocchioInput& p = sh.pinputs[k];
    rnea(m, in.state, in.qddot, rws, tau);
    pin::tau_from_pinocchio(m, in.state, pinocchio::rnea(sh.pmodel, data, p.q, p.v, p.a), tau_pin);
    for (size_t i = 0; i < dof; ++i) {
      worst_tau = std::max(worst_tau, std::abs(tau[i] - tau_pin[i]));
      largest_tau = std::max(largest_tau, std::abs(tau[i]));
    }
    mass_matrix(m, in.state, mws, H);
    pinocchio::crba(sh.pmodel, data, p.q);  // upper triangle only
    for (size_t i = 6; i < dof; ++i)
      for (size_t j = i; j < dof; ++j)
        worst_h = std::max(worst_h, std::abs(H[i * dof + j] - data.M(static_cast<Eigen::Index>(i),
                                                                     static_cast<Eigen::Index>(j))));
  }
  std::printf("check on %zu states: max |tau - tau_pinocchio| = %.3g (largest |tau| %.3g); "
              "max |H - M_pinocchio| (joint block) = %.3g\n",
              sh.inputs.size(), worst_tau, largest_tau, worst_h);
  return worst_tau < 1e-9 * std::max(1.0, largest_tau) && worst_h < 1e-10;
}

void ours_rnea(benchmark::State& st, const Shared* sh) {
  RneaWorkspace ws(sh->model);
  std::vector<double> tau(static_cast<size_t>(sh->model.dof()));
  size_t k = 0;
  for (auto _ : st) {
    const DynamicsInput& in = sh->inputs[k++ & (pool_size - 1)];
    rnea(sh->model, in.state, in.qddot, ws, tau);
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
  }
}

void pinocchio_rnea(benchmark::State& st, const Shared* sh) {
  pinocchio::Data data(sh->pmodel);
  size_t k = 0;
  for (auto _ : st) {
    const pin::PinocchioInput& p = sh->pinputs[k++ & (pool_size - 1)];
    pinocchio::rnea(sh->pmodel, data, p.q, p.v, p.a);
    benchmark::DoNotOptimize(data.tau.data());
    benchmark::ClobberMemory();
  }
}

void ours_mass_matrix(benchmark::State& st, const Shared* sh) {
  MassMatrixWorkspace ws(sh->model);
  std::vector<double> H(static_cast<size_t>(sh->model.dof() * sh->model.dof()));
  size_t k = 0;
  for (auto _ : st) {
    mass_matrix(sh->model, sh->inputs[k++ & (pool_size - 1)].state, ws, H);
    benchmark::DoNotOptimize(H.data());
    benchmark::ClobberMemory();
  }
}

// Pinocchio fills only the upper triangle; ours fills all of H.
void pinocchio_crba(benchmark::State& st, const Shared* sh) {
  pinocchio::Data data(sh->pmodel);
  size_t k = 0;
  for (auto _ : st) {
    pinocchio::crba(sh->pmodel, data, sh->pinputs[k++ & (pool_size - 1)].q);
    benchmark::DoNotOptimize(data.M.data());
    benchmark::ClobberMemory();
  }
}

// Console output as usual, plus the median (or single-run) CPU time of each
// benchmark, for the ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> cpu_ns;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      const std::string name = r.run_name.function_name;
      if (r.run_type == Run::RT_Aggregate || !cpu_ns.count(name))
        cpu_ns[name] = r.GetAdjustedCPUTime();  // in the benchmark's unit: ns here
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace
}  // namespace pdtrack::bench

int main(int argc, char** argv) {
  using namespace pdtrack::bench;
  bool check_only = false;
  std::vector<char*> args{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--check-only") == 0) check_only = true;
    else args.push_back(argv[i]);
  }
  std::string reps = "--benchmark_repetitions=15", inter = "--benchmark_enable_random_interleaving=true",
              aggr = "--benchmark_report_aggregates_only=true";
  if (args.size() == 1) args.insert(args.end(), {reps.data(), inter.data(), aggr.data()});

  const Shared shared;
  std::printf("model: %d bodies, %d DOF; Pinocchio %s (%s) nq %d nv %d\n", shared.model.body_count(),
              shared.model.dof(), PINOCCHIO_VERSION, PDTRACK_PINOCCHIO_VARIANT, shared.pmodel.nq, shared.pmodel.nv);
  if (!check(shared)) {
    std::fprintf(stderr, "pinocchio_bench: our dynamics and Pinocchio's disagree: not timing\n");
    return 1;
  }
  if (check_only) return 0;

  benchmark::RegisterBenchmark("ours_rnea", ours_rnea, &shared);
  benchmark::RegisterBenchmark("pinocchio_rnea", pinocchio_rnea, &shared);
  benchmark::RegisterBenchmark("ours_mass_matrix", ours_mass_matrix, &shared);
  benchmark::RegisterBenchmark("pinocchio_crba", pinocchio_crba, &shared);
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  auto ratio = [&](const char* ours, const char* theirs) {
    if (!reporter.cpu_ns.count(ours) || !reporter.cpu_ns.count(theirs)) return;
    const double a = reporter.cpu_ns[ours], b = reporter.cpu_ns[theirs];
    std::printf("ratio %s / %s = %.0f ns / %.0f ns = %.2fx\n", ours, theirs, a, b, a / b);
  };
  ratio("ours_rnea", "pinocchio_rnea");
  ratio("ours_mass_matrix", "pinocchio_crba");
  return 0;
}
