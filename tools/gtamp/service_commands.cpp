// gtamp plan (embedded cluster), submit, status, cancel, workers: the planning service's client side.
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/navigation/problem.hpp"
#include "gtamp/navigation/validator.hpp"
#include "gtamp/problem/scene.hpp"
#include "gtamp/service/client.hpp"
#include "gtamp/service/cluster.hpp"
#include "gtamp/service/codec.hpp"
#include "gtamp/service/protocol.hpp"
#include "gtamp/service/submission_check.hpp"
#include "gtamp/validator/validator.hpp"

namespace gtamp::cli {
namespace {

namespace svc = gtamp::service;
constexpr int kNoService = 4;  ///< no master answered, or the wait timed out

struct Connection {
  svc::DdsConfig dds = svc::config_from_environment();
  double connect_s = 10;
};

void add_connection_options(CLI::App* sub, Connection& c) {
  sub->add_option("--domain", c.dds.domain, "DDS domain id (default: $GTAMP_DOMAIN or 0)")->check(CLI::Range(0, 232));
  sub->add_option("--profile", c.dds.profile,
                  "DDS profile: loopback, lan, secure or secure-loopback (default: $GTAMP_DDS_PROFILE or loopback)")
      ->check(CLI::IsMember(svc::kProfiles));
  sub->add_option("--security", c.dds.security_dir,
                  "DDS-Security directory for the secure profiles (default: $GTAMP_SECURITY_DIR)");
  sub->add_option("--cluster", c.dds.cluster, "cluster name (default: $GTAMP_CLUSTER or default)");
  sub->add_option("--connect-timeout", c.connect_s, "seconds to wait for a master");
}

/// What a plan from the master is checked against before it is accepted: the client's own
/// problem (a scene for MR-GTAMP, a navigation problem for CBTAMP).
struct PlanCheck {
  std::shared_ptr<const Scene> scene;
  std::optional<proto::NavigationProblem> navigation;
};

/// A plan that fails its check: the message, exit 1.
int rejected_plan(const std::string& id, const std::string& why) {
  std::fprintf(stderr, "error: problem %s: the plan received fails validation against the problem, rejected: %s\n",
               id.c_str(), why.c_str());
  return kRejected;
}

/// The end of a navigation (CBTAMP) problem: the plan listing, makespan, the plan file.
int report_navigation(const std::string& id, const svc::Reply& final, const std::string& plan_out,
                      const PlanCheck& check) {
  proto::NavigationJobReply r;
  if (!r.ParseFromString(final.payload)) return rejected_plan(id, "the reply does not parse");
  if (!r.found()) {
    std::printf("no plan found for %s: %s\n", id.c_str(), final.message.c_str());
    return kRejected;
  }
  if (!check.navigation) return rejected_plan(id, "a navigation plan for a problem that is not a navigation problem");
  const auto v = nav::validate_navigation_plan(*check.navigation, r.plan());
  if (!v.valid) return rejected_plan(id, v.violations.empty() ? "invalid" : v.violations.front());
  if (!plan_out.empty()) write_json_file(plan_out, r.plan());
  std::fputs(r.plan().listing().c_str(), stdout);
  std::printf("plan for %s: makespan %.3f s, sum of costs %.3f s, %s release, %d iterations; %.3f s on the worker\n",
              id.c_str(), r.plan().makespan(), r.plan().sum_of_costs(), r.plan().domain_variant().c_str(),
              r.plan().iterations(), r.seconds());
  return kOk;
}

/// The readable state of a run (the text field, from a master that sends no RunState).
std::string state_text(const proto::ProblemStatus& status) {
  return status.run_state() == proto::RUN_STATE_UNSPECIFIED ? status.state() : svc::to_string(status.run_state());
}

/// "42s", "17m", "5h", "3d".
std::string age_text(double s) {
  char b[32];
  if (s < 120)
    std::snprintf(b, sizeof b, "%.0fs", s);
  else if (s < 7200)
    std::snprintf(b, sizeof b, "%.0fm", s / 60);
  else if (s < 172800)
    std::snprintf(b, sizeof b, "%.0fh", s / 3600);
  else
    std::snprintf(b, sizeof b, "%.0fd", s / 86400);
  return b;
}

bool is_navigation(const std::string& path, bool flag) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return flag || ext == ".yaml" || ext == ".yml";
}

int report_final(const std::string& id, const svc::Reply& final, const std::string& plan_out, const PlanCheck& check);

/// Follows a problem to its end; prints progress (a bar on a terminal, lines otherwise) and
/// the outcome, writes the plan once it is validated. Returns the exit code.
int follow(svc::Client& client, const std::string& id, double wait_s, const std::string& plan_out, bool quiet,
           const PlanCheck& check) {
  const bool tty = isatty(STDERR_FILENO);
  auto last_line = std::chrono::steady_clock::now() - std::chrono::seconds(10);
  auto final = client.wait(id, wait_s, [&](const svc::Reply& e) {
    if (quiet || e.kind != svc::ReplyKind::kProgress) return;  // an "accepted" answers a re-sent submission
    proto::SearchReport r;
    r.ParseFromString(e.payload);
    char line[256];
    if (e.status == svc::ReplyStatus::kPredicates)
      std::snprintf(line, sizeof line, "predicates computed");
    else
      std::snprintf(
          line, sizeof line, "%6.1fs  %d groundings (%d failed, %d partial, %d complete)  best: %s", r.elapsed_s(),
          r.groundings(), r.grounding_failures(), r.grounding_partial(), r.grounding_complete(),
          r.found()
              ? (std::to_string(r.time_steps()) + " steps, " + std::to_string(r.moved_objects()) + " moved").c_str()
              : "none yet");
    if (tty) {
      std::fprintf(stderr, "\r\033[K[%s] %s", id.c_str(), line);
    } else if (e.status != svc::ReplyStatus::kSearching ||
               std::chrono::steady_clock::now() - last_line > std::chrono::seconds(5)) {
      std::fprintf(stderr, "[%s] %s\n", id.c_str(), line);
      last_line = std::chrono::steady_clock::now();
    }
  });
  if (tty && !quiet) std::fprintf(stderr, "\n");
  if (!final) {
    std::printf("problem %s: no answer within %.0f s\n", id.c_str(), wait_s);
    return kNoService;
  }
  return report_final(id, *final, plan_out, check);
}

/// The final reply of a problem: its outcome printed, its plan (validated first) written.
int report_final(const std::string& id, const svc::Reply& reply, const std::string& plan_out, const PlanCheck& check) {
  const svc::Reply* final = &reply;
  if (final->status == svc::ReplyStatus::kNavigation) return report_navigation(id, *final, plan_out, check);
  proto::SearchReport r;
  if (!r.ParseFromString(final->payload)) return rejected_plan(id, "the reply does not parse");
  if (final->kind == svc::ReplyKind::kError) {
    std::fprintf(stderr, "error: problem %s: %s\n", id.c_str(), final->message.c_str());
    return final->status == svc::ReplyStatus::kBadInput ? kBadInput : kInternal;
  }
  if (final->kind == svc::ReplyKind::kCancelled) {
    std::printf("problem %s: cancelled (%s)\n", id.c_str(), final->message.c_str());
    return kRejected;
  }
  if (final->kind == svc::ReplyKind::kNoPlan) {
    std::printf("no plan found for %s in %.2f s (%s): %s\n", id.c_str(), r.elapsed_s(),
                svc::to_string(r.no_plan_reason()).c_str(), final->message.c_str());
    return kRejected;
  }
  if (!check.scene) return rejected_plan(id, "an MR-GTAMP plan for a navigation problem");
  const ValidationReport v = validate_plan(*check.scene, r.plan());
  if (!v.valid) return rejected_plan(id, v.violations.empty() ? "invalid" : v.violations.front().to_string());
  if (!plan_out.empty()) write_json_file(plan_out, r.plan());
  std::printf(
      "plan for %s: %d time steps, %.2f s to execute, %d objects moved; first plan after %.2f s, best after "
      "%.2f s, total %.2f s\n",
      id.c_str(), r.time_steps(), r.plan().duration_s(), r.moved_objects(), r.seconds_to_first(), r.seconds_to_best(),
      r.elapsed_s());
  std::printf(
      "time: predicates %.2f s, MIP %.2f s, grounding %.2f s (summed over workers); %d iterations, %d skeletons, "
      "%d groundings\n",
      r.predicate_seconds(), r.mip_seconds(), r.grounding_seconds(), r.iterations(), r.skeletons(), r.groundings());
  for (int i = 0; i < r.plan().steps_size(); ++i) {
    std::printf("  step %d [%.2f-%.2f s]:", i + 1, r.plan().steps(i).start_time(), r.plan().steps(i).end_time());
    for (const auto& a : r.plan().steps(i).actions())
      std::printf(" %s %s->%s (%s)", a.object().c_str(), a.pick_robot().c_str(), a.place_robot().c_str(),
                  a.region().c_str());
    std::printf("\n");
  }
  return kOk;
}

struct PlanArgs {
  std::string problem, plan_out;
  double budget = 0;
  bool first = false, quiet = false, wait = false, navigation = false, detach = false;
  std::uint64_t seed = 1;
  int workers = 0;
  std::string planner = "ours";
  bool in_process = false;
  Connection conn;
  std::string id;
};

int run_plan_embedded(const PlanArgs& a) {
  proto::SubmitRequest request = svc::read_submission(a.problem, a.budget, a.first);
  svc::DdsConfig dds = a.conn.dds;
  dds.cluster = "embedded-" + svc::random_id();
  const int workers = a.workers > 0 ? a.workers : std::max(1u, std::thread::hardware_concurrency());
  svc::EmbeddedCluster cluster(dds, workers);
  svc::Client client(cluster.participant());
  if (!client.wait_for_master(10)) throw std::runtime_error("the embedded master did not come up");
  const double budget = request.budget_s() > 0 ? request.budget_s() : Scene::load(a.problem).settings().time_budget_s;
  const std::string id = client.submit(request);
  PlanCheck check;
  check.scene = std::make_shared<const Scene>(Scene::load(a.problem));
  return follow(client, id, budget + 30, a.plan_out, a.quiet, check);
}

/// A participant and a client on it; the client (its readers and writers) goes first.
struct Session {
  std::unique_ptr<svc::Participant> participant;
  std::unique_ptr<svc::Client> client;
  ~Session() { client.reset(); }
};

/// Nothing when no master answers within the connection timeout.
std::unique_ptr<Session> connect(const Connection& c) {
  auto s = std::make_unique<Session>();
  s->participant = std::make_unique<svc::Participant>(c.dds, "client");
  s->client = std::make_unique<svc::Client>(*s->participant);
  if (!s->client->wait_for_master(c.connect_s)) return nullptr;
  return s;
}

int no_master(const Connection& c) {
  std::fprintf(stderr, "error: no gtamp master answered on domain %d, cluster '%s' within %.0f s\n", c.dds.domain,
               c.dds.cluster.c_str(), c.connect_s);
  return kNoService;
}

}  // namespace

void add_service_commands(CLI::App& app, CommandTable& commands) {
  static PlanArgs plan, submit;
  auto* plan_cmd =
      app.add_subcommand("plan", "Plan a problem (MR-GTAMP) on an embedded master and workers; write a validated plan");
  plan_cmd->add_option("problem", plan.problem, "problem JSON")->required();
  plan_cmd->add_option("-o,--output", plan.plan_out, "write the plan JSON here");
  plan_cmd->add_option("--budget", plan.budget, "time budget in s (default: settings.time_budget_s)");
  plan_cmd->add_flag("--first", plan.first, "stop at the first validated plan");
  plan_cmd->add_flag("-q,--quiet", plan.quiet, "no progress lines on stderr");
  plan_cmd->add_option("--workers", plan.workers, "workers of each kind (default: the number of cores)")
      ->check(CLI::PositiveNumber);
  plan_cmd->add_option("--domain", plan.conn.dds.domain, "DDS domain id of the embedded cluster")
      ->check(CLI::Range(0, 232));
  plan_cmd->add_option("--planner", plan.planner, "ours (MR-GTAMP), ap1 or ap2 (the Sec. 5.1 baselines, in-process)")
      ->check(CLI::IsMember({"ours", "ap1", "ap2"}));
  plan_cmd->add_flag("--in-process", plan.in_process, "call the planning library directly, without DDS");
  commands.add(plan_cmd, []() -> int {
    if (plan.in_process || plan.planner != "ours")
      return run_plan_in_process(plan.problem, plan.plan_out, plan.budget, plan.first, plan.quiet, plan.planner,
                                 plan.workers > 0 ? plan.workers : 1);
    return run_plan_embedded(plan);
  });

  auto* submit_cmd = app.add_subcommand("submit", "Send a problem to a running master (gtamp-master)");
  submit_cmd->add_option("problem", submit.problem, "problem JSON")->required();
  submit_cmd->add_flag("--wait", submit.wait, "follow it to the end (progress on stderr)");
  submit_cmd->add_flag("--detach", submit.detach,
                       "with --wait: the problem runs on should this client die (without --wait it always does)");
  submit_cmd->add_option("-o,--output", submit.plan_out, "with --wait: write the plan JSON here");
  submit_cmd->add_option("--budget", submit.budget, "time budget in s (default: settings.time_budget_s)");
  submit_cmd->add_flag("--first", submit.first, "stop at the first validated plan");
  submit_cmd->add_flag("-q,--quiet", submit.quiet, "no progress on stderr");
  submit_cmd->add_flag("--navigation", submit.navigation,
                       "the file is a CBTAMP navigation problem (implied for .yaml maps)");
  submit_cmd->add_option("--seed", submit.seed, "navigation problems: roadmap seed");
  add_connection_options(submit_cmd, submit.conn);
  commands.add(submit_cmd, []() -> int {
    const bool navigation = is_navigation(submit.problem, submit.navigation);
    proto::SubmitRequest request;
    proto::NavigationJob nav_job;
    PlanCheck check;
    if (navigation) {
      *nav_job.mutable_problem() = nav::load_navigation_problem(submit.problem, submit.seed);
      nav_job.set_seed(submit.seed);
      nav_job.set_budget_s(submit.budget);
      svc::check_submission_numbers(nav_job, submit.problem);
      check.navigation = nav_job.problem();
    } else {
      request = svc::read_submission(submit.problem, submit.budget, submit.first);
      check.scene = std::make_shared<const Scene>(Scene::load(submit.problem));
    }
    auto session = connect(submit.conn);
    if (!session) return no_master(submit.conn);
    svc::Client* client = session->client.get();
    const bool detached = !submit.wait || submit.detach;
    const std::string id =
        navigation ? client->submit_navigation(nav_job, detached) : client->submit(request, detached);
    auto accepted = client->next_reply(id, submit.conn.connect_s);
    if (!accepted) return no_master(submit.conn);
    if (svc::is_final(accepted->kind)) {
      std::fprintf(stderr, "error: problem %s: %s\n", id.c_str(), accepted->message.c_str());
      return accepted->status == svc::ReplyStatus::kBadInput ? kBadInput : kInternal;
    }
    if (!submit.wait) {
      std::printf("%s\n", id.c_str());
      return kOk;
    }
    std::fprintf(stderr, "submitted %s\n", id.c_str());
    const double budget = navigation               ? (submit.budget > 0 ? submit.budget : 60.0)
                          : request.budget_s() > 0 ? request.budget_s()
                                                   : request.problem().settings().time_budget_s();
    return follow(*client, id, (budget > 0 ? budget : 60) + 60, submit.plan_out, submit.quiet, check);
  });

  static Connection result_conn;
  static std::string result_id, result_out, result_problem;
  static bool result_wait = false, result_navigation = false;
  static double result_timeout = 3600;
  auto* result_cmd = app.add_subcommand(
      "result", "The plan of a problem from the master's store (waiting for it with --wait); validated first");
  result_cmd->add_option("id", result_id, "problem id (as printed by submit)")->required();
  result_cmd->add_flag("--wait", result_wait, "wait until the problem ends");
  result_cmd->add_option("--timeout", result_timeout, "with --wait: give up after this many seconds")
      ->capture_default_str()
      ->check(CLI::Range(0.0, svc::kMaxBudgetS));
  result_cmd->add_option("-o,--output", result_out, "write the plan JSON here");
  result_cmd->add_option("--problem", result_problem,
                         "validate the plan against this problem file (default: the submission the master kept)");
  result_cmd->add_flag("--navigation", result_navigation, "with --problem: the file is a CBTAMP navigation problem");
  add_connection_options(result_cmd, result_conn);
  commands.add(result_cmd, []() -> int {
    PlanCheck check;
    if (!result_problem.empty()) {
      if (is_navigation(result_problem, result_navigation))
        check.navigation = nav::load_navigation_problem(result_problem, 1);
      else
        check.scene = std::make_shared<const Scene>(Scene::load(result_problem));
    }
    auto session = connect(result_conn);
    if (!session) return no_master(result_conn);
    svc::Client* client = session->client.get();
    const auto t0 = std::chrono::steady_clock::now();
    auto waited = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    std::string last_state;
    for (;;) {
      auto reply = client->result(result_id, result_conn.connect_s);
      if (!reply) {
        // The master may be restarting: with --wait, ask again until the timeout.
        if (result_wait && waited() < result_timeout) continue;
        return no_master(result_conn);
      }
      if (reply->status == svc::ReplyStatus::kUnknownProblem) {
        std::fprintf(stderr, "error: %s\n", reply->message.c_str());
        return kRejected;
      }
      proto::StoredResult stored;
      if (!stored.ParseFromString(reply->payload)) {
        std::fprintf(stderr, "error: problem %s: the master's answer does not parse\n", result_id.c_str());
        return kInternal;
      }
      const std::string state = state_text(stored.status());
      if (!stored.finished()) {
        if (state != last_state)
          std::fprintf(stderr, "problem %s: %s, submitted %.1f s ago, best so far %s\n", result_id.c_str(),
                       state.c_str(), stored.status().age_s(),
                       stored.status().best_time_steps()
                           ? (std::to_string(stored.status().best_time_steps()) + " steps").c_str()
                           : "none");
        last_state = state;
        if (!result_wait || waited() >= result_timeout) {
          std::printf("problem %s: not finished (%s)\n", result_id.c_str(), state.c_str());
          return kNoService;
        }
        std::this_thread::sleep_for(std::chrono::seconds(1));
        continue;
      }
      if (result_problem.empty()) {  // validate against the submission the master kept
        if (stored.submit_kind() == svc::to_string(svc::SubmitKind::kNavigation)) {
          proto::NavigationJob job;
          if (job.ParseFromString(stored.submission())) check.navigation = job.problem();
        } else {
          proto::SubmitRequest request;
          if (request.ParseFromString(stored.submission()))
            check.scene = std::make_shared<const Scene>(
                Scene::from_received(request.problem(), "the stored submission of " + result_id));
        }
      }
      const auto kind = svc::parse<svc::ReplyKind>(stored.final_kind());
      const auto status = svc::parse<svc::ReplyStatus>(stored.final_status());
      if (!kind || !status) {
        std::fprintf(stderr, "error: problem %s: the stored result has the unknown kind '%s'\n", result_id.c_str(),
                     stored.final_kind().c_str());
        return kInternal;
      }
      svc::Reply final{*kind, *status, result_id, stored.final_message(), stored.final_payload()};
      return report_final(result_id, final, result_out, check);
    }
  });

  static Connection status_conn, cancel_conn, workers_conn;
  static std::string status_id, cancel_id;
  auto* status_cmd = app.add_subcommand(
      "status", "Problems in the master's store (or one): state, age since submission, run time, best plan so far");
  status_cmd->add_option("id", status_id, "problem id (default: all)");
  add_connection_options(status_cmd, status_conn);
  commands.add(status_cmd, []() -> int {
    auto session = connect(status_conn);
    if (!session) return no_master(status_conn);
    svc::Client* client = session->client.get();
    auto s = client->status(status_id, status_conn.connect_s);
    if (!s) return no_master(status_conn);
    if (s->problems().empty()) {
      if (!status_id.empty()) {
        std::printf("no problem with id '%s'\n", status_id.c_str());
        return kRejected;
      }
      std::printf("no problems\n");
    }
    for (const auto& pr : s->problems())
      std::printf("%-36s %-10s age %8s  run %7.1fs  best %s  %s%s\n", pr.problem_id().c_str(), state_text(pr).c_str(),
                  age_text(pr.age_s()).c_str(), pr.elapsed_s(),
                  pr.best_time_steps() ? (std::to_string(pr.best_time_steps()) + " steps").c_str() : "-",
                  pr.name().c_str(), pr.message().empty() ? "" : ("  (" + pr.message() + ")").c_str());
    return kOk;
  });

  auto* cancel_cmd = app.add_subcommand("cancel", "Cancel a problem; its workers stop within a second");
  cancel_cmd->add_option("id", cancel_id, "problem id")->required();
  add_connection_options(cancel_cmd, cancel_conn);
  commands.add(cancel_cmd, []() -> int {
    auto session = connect(cancel_conn);
    if (!session) return no_master(cancel_conn);
    svc::Client* client = session->client.get();
    auto ack = client->cancel(cancel_id, cancel_conn.connect_s);
    if (!ack) return no_master(cancel_conn);
    if (ack->status != svc::ReplyStatus::kOk) {
      std::fprintf(stderr, "error: %s\n", ack->message.c_str());
      return kRejected;
    }
    std::printf("cancel acknowledged for %s (%s)\n", cancel_id.c_str(), ack->message.c_str());
    return kOk;
  });

  auto* workers_cmd = app.add_subcommand("workers", "Workers that are up and what each is doing");
  add_connection_options(workers_cmd, workers_conn);
  static double listen_s = 1.5;
  workers_cmd->add_option("--listen", listen_s, "seconds to listen for worker status");
  commands.add(workers_cmd, []() -> int {
    svc::Participant p(workers_conn.dds, "client");
    svc::Client client(p);
    const auto list = client.workers(listen_s);
    if (list.empty()) {
      std::printf("no workers heard on domain %d, cluster '%s'\n", workers_conn.dds.domain,
                  workers_conn.dds.cluster.c_str());
      return kNoService;
    }
    std::printf("%-40s %-11s %-16s %8s %6s  %s\n", "worker", "kind", "host", "pid", "done", "doing");
    for (const auto& w : list)
      std::printf("%-40s %-11s %-16s %8d %6d  %s\n", w.worker_id().c_str(), w.kind().c_str(), w.host().c_str(), w.pid(),
                  w.jobs_done(),
                  w.current_job().empty() ? "idle" : (w.current_job() + " of " + w.current_problem()).c_str());
    return kOk;
  });
}

}  // namespace gtamp::cli
