// Benchmarks of the foundation on the chair: building every domain, and the robot-robot
// collision query that every solver asks millions of times (cold: first time a pair is asked;
// memoized: asked again). After the Google Benchmark runs it prints the latency distribution of
// single cold queries measured one by one, since the target is a median.
// `--problem=FILE` runs them on another problem with an operation named attach_side, such as
// examples/chair-mesh.yaml.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "tenon/core/random.h"
#include "tenon/domain/domain.h"
#include "tenon/domain/robot_collision.h"
#include "tenon/io/problem_yaml.h"

namespace {

using namespace tenon;

std::string& problem_file() {
  static std::string file = std::string(TENON_SOURCE_DIR) + "/examples/chair.yaml";
  return file;
}

const scene::Problem& chair() {
  static const scene::Problem problem = io::load_problem(problem_file());
  return problem;
}

// Takes --problem=FILE out of the arguments, before Google Benchmark reads them.
void take_problem_argument(int& argc, char** argv) {
  const std::string flag = "--problem=";
  int kept = 0;
  for (int i = 0; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument.rfind(flag, 0) == 0) {
      problem_file() = argument.substr(flag.size());
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
}

domain::Domains build(int threads) {
  domain::DomainOptions options;
  options.threads = threads;
  return domain::build_domains(chair(), options);
}

const domain::Domains& chair_domains() {
  static const domain::Domains domains = build(0);
  return domains;
}

void BM_BuildChairDomains(benchmark::State& state) {
  std::size_t values = 0, smallest = ~std::size_t{0}, largest = 0;
  for (auto _ : state) {
    const auto domains = build(static_cast<int>(state.range(0)));
    values = domains.total_values();
    for (const auto& v : domains.variables) {
      smallest = std::min(smallest, v.values.size());
      largest = std::max(largest, v.values.size());
    }
    benchmark::DoNotOptimize(values);
  }
  state.counters["values"] = static_cast<double>(values);
  state.counters["smallest_domain"] = static_cast<double>(smallest);
  state.counters["largest_domain"] = static_cast<double>(largest);
}
BENCHMARK(BM_BuildChairDomains)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

struct Query {
  VariableId x, y;
  ValueId u, v;
};

// Random value pairs of two variables of one operation of the chair (the 4-robot one).
std::vector<Query> random_queries(std::size_t count, std::uint64_t seed) {
  const auto& domains = chair_domains();
  const auto operation = chair().find_operation("attach_side");
  const auto& vars = domains.of_operation[operation->index()];
  Rng rng(seed);
  std::vector<Query> queries;
  queries.reserve(count);
  while (queries.size() < count) {
    const VariableId x = vars[rng.index(vars.size())];
    const VariableId y = vars[rng.index(vars.size())];
    if (x == y) continue;
    queries.push_back({x, y, ValueId(rng.index(domains.variable(x).values.size())),
                       ValueId(rng.index(domains.variable(y).values.size()))});
  }
  return queries;
}

void warm_tables(domain::RobotCollisionQuery& query, const std::vector<Query>& queries) {
  // Allocates every pair table once, outside the timed region.
  for (std::size_t i = 0; i < std::min<std::size_t>(queries.size(), 64); ++i) {
    benchmark::DoNotOptimize(query.collide(queries[i].x, queries[i].u, queries[i].y, queries[i].v));
  }
}

void BM_CollisionQueryCold(benchmark::State& state) {
  const auto& domains = chair_domains();
  const auto queries = random_queries(2'000'000, 7);
  auto query = std::make_unique<domain::RobotCollisionQuery>(domains, *chair().team.model);
  warm_tables(*query, queries);
  std::size_t i = 64;
  for (auto _ : state) {
    if (i == queries.size()) {
      state.PauseTiming();
      query = std::make_unique<domain::RobotCollisionQuery>(domains, *chair().team.model);
      warm_tables(*query, queries);
      i = 64;
      state.ResumeTiming();
    }
    const auto& q = queries[i++];
    benchmark::DoNotOptimize(query->collide(q.x, q.u, q.y, q.v));
  }
  const auto& s = query->statistics();
  state.counters["narrow_share"] = static_cast<double>(s.narrow_phase_queries) /
                                   static_cast<double>(std::max<std::uint64_t>(1, s.queries));
}
BENCHMARK(BM_CollisionQueryCold);

void BM_CollisionQueryMemoized(benchmark::State& state) {
  const auto queries = random_queries(4096, 11);
  domain::RobotCollisionQuery query(chair_domains(), *chair().team.model);
  for (const auto& q : queries) benchmark::DoNotOptimize(query.collide(q.x, q.u, q.y, q.v));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& q = queries[i++ & 4095];
    benchmark::DoNotOptimize(query.collide(q.x, q.u, q.y, q.v));
  }
}
BENCHMARK(BM_CollisionQueryMemoized);

void print_cold_latency_distribution() {
  const auto queries = random_queries(200'000, 13);
  domain::RobotCollisionQuery query(chair_domains(), *chair().team.model);
  warm_tables(query, queries);
  std::vector<double> nanoseconds;
  nanoseconds.reserve(queries.size());
  for (std::size_t i = 64; i < queries.size(); ++i) {
    const auto& q = queries[i];
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(query.collide(q.x, q.u, q.y, q.v));
    const auto stop = std::chrono::steady_clock::now();
    nanoseconds.push_back(std::chrono::duration<double, std::nano>(stop - start).count());
  }
  std::sort(nanoseconds.begin(), nanoseconds.end());
  auto at = [&](double share) {
    return nanoseconds[static_cast<std::size_t>(share * (nanoseconds.size() - 1))];
  };
  double total = 0;
  for (double t : nanoseconds) total += t;
  const auto& s = query.statistics();
  std::printf(
      "robot-robot collision query, %zu first-time random pairs of attach_side (one core):\n"
      "  median %.0f ns, p90 %.0f ns, p99 %.0f ns, mean %.0f ns; %.1f%% reached the narrow phase\n",
      nanoseconds.size(), at(0.5), at(0.9), at(0.99),
      total / static_cast<double>(nanoseconds.size()),
      100.0 * static_cast<double>(s.narrow_phase_queries) / static_cast<double>(s.queries));
}

}  // namespace

int main(int argc, char** argv) {
  take_problem_argument(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_cold_latency_distribution();
  return 0;
}
