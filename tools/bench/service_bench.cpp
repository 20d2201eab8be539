// Service benchmark: time to the first validated plan through the DDS service (embedded
// clusters, intra-process: master + 2 predicate workers + 1 solver + N grounding workers,
// and master + N workers of each kind) against the planning library called directly (scene
// built from the problem message inside the timing, 2 predicate threads, 1 grounding thread),
// per problem and seed, all measured side by side in one run (each seed runs every
// configuration back to back, so machine noise hits them alike). Then throughput: all seeds
// of a problem submitted at once to a cluster of N workers of each kind, wall time until
// every plan is back, as a ratio to N = 1.
//   service_bench [--seeds 10] [--timeout 120] [--grounders 1,2,4] [--throughput 1,2,4] problem.json...
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gtamp/master/mcts.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/service/client.hpp"
#include "gtamp/service/cluster.hpp"
#include "gtamp/service/codec.hpp"
#include "gtamp/service/protocol.hpp"
#include "gtamp/validator/validator.hpp"

namespace {
using Clock = std::chrono::steady_clock;
namespace svc = gtamp::service;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// A library run: seconds to a validated first plan (negative on failure), the part of them
/// spent on the predicates (which grounding workers cannot shorten) and the groundings run.
struct LibraryRun {
  double seconds = -1;
  double predicate_seconds = 0;
  int groundings = 0;
};

/// From the problem message to a plan, as the service goes: the scene (URDFs, collision
/// world) is built inside the timing, as every daemon builds it for a submitted problem.
LibraryRun run_library(const gtamp::proto::Problem& problem, const std::string& file, const std::string& dir,
                       double timeout) {
  const auto t0 = Clock::now();
  const auto scene = gtamp::Scene::from_proto(problem, file, dir);
  const auto deadline = gtamp::Deadline::in(timeout);
  const auto table = gtamp::compute_predicates(scene, deadline, 2);
  const double predicate_seconds = since(t0);
  gtamp::SearchOptions options;
  options.deadline = deadline;
  options.stop_at_first = true;
  const auto result = gtamp::search_plan(scene, table, options);
  const double t = since(t0);
  LibraryRun run;
  run.seconds = result.found && gtamp::validate_plan(scene, result.plan).valid ? t : -1;
  run.predicate_seconds = predicate_seconds;
  run.groundings = result.stats.groundings;
  return run;
}

double run_service(svc::Client& client, const gtamp::Scene& scene, const gtamp::proto::Problem& problem,
                   const std::string& dir, double timeout) {
  gtamp::proto::SubmitRequest request;
  *request.mutable_problem() = problem;
  gtamp::inline_files(*request.mutable_problem(), dir);
  request.set_budget_s(timeout);
  request.set_first(true);
  const auto t0 = Clock::now();
  const std::string id = client.submit(request);
  const auto reply = client.wait(id, timeout + 30);
  const double t = since(t0);
  if (!reply || reply->kind != svc::ReplyKind::kPlan) return -1;
  gtamp::proto::SearchReport report;
  report.ParseFromString(reply->payload);
  return gtamp::validate_plan(scene, report.plan()).valid ? t : -1;
}

/// CPU seconds (user + system) this process has used so far: the embedded cluster's threads.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Wall seconds until every seed of `problem` submitted at once has a validated plan from a
/// fresh cluster of `workers` workers of each kind; negative when one fails. `cpu` gets the
/// CPU seconds the run used.
double run_throughput(svc::DdsConfig config, int workers, const gtamp::proto::Problem& problem, const std::string& file,
                      const std::string& dir, int seeds, double timeout, double& cpu) {
  config.cluster = "bench-" + svc::random_id();
  svc::EmbeddedCluster cluster(config, workers, workers, workers);
  svc::Client client(cluster.participant());
  if (!client.wait_for_master(10)) return -1;
  // Every worker announced (the master dispatches only to workers it has heard from).
  for (int i = 0; i < 20 && static_cast<int>(client.workers(0.6).size()) < 3 * workers; ++i) {
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  std::vector<std::pair<std::string, gtamp::Scene>> runs;
  const auto t0 = Clock::now();
  const double cpu0 = cpu_seconds();
  for (int s = 0; s < seeds; ++s) {
    gtamp::proto::SubmitRequest request;
    *request.mutable_problem() = problem;
    request.mutable_problem()->mutable_settings()->set_seed(1000 + s);
    gtamp::inline_files(*request.mutable_problem(), dir);
    request.set_budget_s(timeout);
    request.set_first(true);
    runs.emplace_back(client.submit(request), gtamp::Scene::from_proto(request.problem(), file, dir));
  }
  bool ok = true;
  for (const auto& [id, scene] : runs) {
    const auto reply = client.wait(id, timeout + 30);
    gtamp::proto::SearchReport report;
    const bool plan = reply && reply->kind == svc::ReplyKind::kPlan;
    if (plan) report.ParseFromString(reply->payload);
    ok = ok && plan && gtamp::validate_plan(scene, report.plan()).valid;
  }
  cpu = cpu_seconds() - cpu0;
  return ok ? since(t0) : -1;
}

std::vector<int> int_list(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  for (std::string n; std::getline(ss, n, ',');) out.push_back(std::atoi(n.c_str()));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 10;
  double timeout = 120.0;
  std::vector<int> grounders = {1, 2, 4};
  std::vector<int> throughput = {1, 2, 4};
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--seeds" && a + 1 < argc) {
      seeds = std::atoi(argv[++a]);
    } else if (arg == "--timeout" && a + 1 < argc) {
      timeout = std::atof(argv[++a]);
    } else if (arg == "--grounders" && a + 1 < argc) {
      grounders = int_list(argv[++a]);
    } else if (arg == "--throughput" && a + 1 < argc) {
      throughput = int_list(argv[++a]);
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr,
                   "usage: service_bench [--seeds 10] [--timeout 120] [--grounders 1,2,4] [--throughput 1,2,4] "
                   "problem.json...\n");
      return arg == "--help" || arg == "-h" ? 0 : 2;
    } else {
      files.push_back(arg);
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "service_bench: no problem file given (--help for usage)\n");
    return 2;
  }
  svc::DdsConfig config = svc::config_from_environment();
  // The clusters of the latency table: N grounders beside 2 predicate workers and 1 solver
  // (the figure), then N workers of each kind (what `gtamp plan --workers N` runs).
  struct Setup {
    std::string label;
    int predicates, solvers, grounders;
    std::unique_ptr<svc::EmbeddedCluster> cluster;
    std::unique_ptr<svc::Client> client;
  };
  std::vector<Setup> setups;
  for (int n : grounders) setups.push_back({"DDS " + std::to_string(n) + " grounding", 2, 1, n, nullptr, nullptr});
  for (int n : throughput) setups.push_back({"DDS " + std::to_string(n) + " of each kind", n, n, n, nullptr, nullptr});
  for (auto& st : setups) {
    config.cluster = "bench-" + svc::random_id();
    st.cluster = std::make_unique<svc::EmbeddedCluster>(config, st.predicates, st.solvers, st.grounders);
    st.client = std::make_unique<svc::Client>(st.cluster->participant());
    if (!st.client->wait_for_master(10)) {
      std::fprintf(stderr, "the embedded master of '%s' did not come up\n", st.label.c_str());
      return 3;
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // every worker announced
  // Ratios: DDS(1 grounding) / library, then each setup against the first of its family.
  auto base_of = [&](std::size_t k) { return k < grounders.size() ? 0 : grounders.size(); };
  std::vector<std::string> header = {"problem", "seeds", "library median s"};
  for (const auto& st : setups) header.push_back(st.label + " median s");
  header.push_back("DDS(1 grounding) / library");
  for (std::size_t k = 0; k < setups.size(); ++k)
    if (k != base_of(k)) header.push_back(setups[k].label + " vs " + setups[base_of(k)].label);
  // Amdahl: the predicates (2 workers in every "N grounding" cluster) come before the search;
  // with the search a fraction s of the time, 2 grounding workers give at most 1/(1-s/2).
  header.push_back("groundings to first plan");
  header.push_back("search share");
  header.push_back("bound for 2 grounding");
  header.push_back("failures");
  std::printf("|");
  for (const auto& h : header) std::printf(" %s |", h.c_str());
  std::printf("\n|");
  for (std::size_t k = 0; k < header.size(); ++k) std::printf("---|");
  std::printf("\n");
  for (const auto& file : files) {
    gtamp::proto::Problem problem;
    gtamp::read_json_file(file, problem);
    const std::string dir = file.find('/') == std::string::npos ? "." : file.substr(0, file.find_last_of('/'));
    std::vector<double> lib, overhead, groundings, share, bound;
    std::vector<std::vector<double>> times(setups.size()), ratios(setups.size());
    int failures = 0;
    for (int s = 0; s < seeds; ++s) {
      problem.mutable_settings()->set_seed(1000 + s);
      const auto scene = gtamp::Scene::from_proto(problem, file, dir);
      const LibraryRun library = run_library(problem, file, dir, timeout);
      const double tl = library.seconds;
      std::vector<double> td;
      for (auto& st : setups) td.push_back(run_service(*st.client, scene, problem, dir, timeout));
      std::fprintf(stderr, "%s seed %d: library %.2f s", file.c_str(), 1000 + s, tl);
      for (std::size_t k = 0; k < setups.size(); ++k)
        std::fprintf(stderr, ", %s %.2f s", setups[k].label.c_str(), td[k]);
      std::fprintf(stderr, "\n");
      if (tl <= 0 || std::any_of(td.begin(), td.end(), [](double t) { return t <= 0; })) {
        ++failures;
        continue;
      }
      lib.push_back(tl);
      groundings.push_back(library.groundings);
      share.push_back(std::clamp((tl - library.predicate_seconds) / tl, 0.0, 1.0));
      bound.push_back(1.0 / (1.0 - share.back() / 2.0));
      if (!grounders.empty()) overhead.push_back(td[0] / tl);
      for (std::size_t k = 0; k < setups.size(); ++k) {
        times[k].push_back(td[k]);
        ratios[k].push_back(td[base_of(k)] / td[k]);
      }
    }
    std::printf("| %s | %d | %.2f | ", problem.name().c_str(), seeds, median(lib));
    for (const auto& t : times) std::printf("%.2f | ", median(t));
    std::printf("%.3f | ", median(overhead));
    for (std::size_t k = 0; k < setups.size(); ++k)
      if (k != base_of(k)) std::printf("%.2fx | ", median(ratios[k]));
    std::printf("%.0f | %.2f | %.2fx | %d |\n", median(groundings), median(share), median(bound), failures);
  }
  std::printf(
      "\nratios are medians of per-seed ratios; a seed counts only when every configuration found a validated plan;\n"
      "search share: the library run's time after its predicates (MIP and groundings) over its total; bound:\n"
      "1/(1 - share/2), the most 2 grounding workers can give if they halved the whole search (Amdahl)\n");
  setups.clear();
  if (throughput.empty()) return 0;
  std::printf("\n| problem | problems at once | ");
  for (int n : throughput) std::printf("%d worker%s of each kind: wall s | ", n, n > 1 ? "s" : "");
  for (int n : throughput)
    if (n != throughput.front()) std::printf("speed-up %d vs %d | ", n, throughput.front());
  // A run cannot end before its CPU work is spread over the machine's cores.
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::printf("CPU s with %d | bound on any speed-up (%u cores) |", throughput.front(), cores);
  std::printf("\n|---|---|");
  for (std::size_t i = 0; i + 1 < 2 * throughput.size() + 2; ++i) std::printf("---|");
  std::printf("\n");
  for (const auto& file : files) {
    gtamp::proto::Problem problem;
    gtamp::read_json_file(file, problem);
    const std::string dir = file.find('/') == std::string::npos ? "." : file.substr(0, file.find_last_of('/'));
    std::map<int, double> wall, cpu;
    for (int n : throughput) {
      wall[n] = run_throughput(config, n, problem, file, dir, seeds, timeout, cpu[n]);
      std::fprintf(stderr, "%s: %d seeds at once on %d workers of each kind: %.2f s\n", file.c_str(), seeds, n,
                   wall[n]);
    }
    std::printf("| %s | %d | ", problem.name().c_str(), seeds);
    for (int n : throughput) std::printf(wall[n] > 0 ? "%.2f | " : "failed | ", wall[n]);
    for (int n : throughput)
      if (n != throughput.front()) {
        if (wall[n] > 0 && wall[throughput.front()] > 0)
          std::printf("%.2fx | ", wall[throughput.front()] / wall[n]);
        else
          std::printf("- | ");
      }
    const double first = wall[throughput.front()];
    std::printf("%.1f | %.2fx |\n", cpu[throughput.front()],
                first > 0 ? first / (cpu[throughput.front()] / cores) : 0.0);
  }
  return 0;
}
