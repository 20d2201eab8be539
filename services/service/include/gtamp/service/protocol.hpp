#pragma once
/// Topic names and message kinds of the planning service (all under "gtamp/<cluster>/").
///
///   submit     client -> master   kind "submit" (SubmitRequest) or "submit_nav" (NavigationJob)
///   control    client -> master   kind "cancel" | "status"
///   replies    master -> clients  kind "accepted" | "progress" | "plan" | "no_plan" | "error" | "cancelled" | "status"
///                                 | "cancel_ack" (status "ok" or "unknown_problem")
///   problems   master -> workers  ProblemBundle, keyed by problem id, transient-local
///   cancel     master -> workers  a problem id, or a job id
///   jobs/<id>  master -> one worker  kind "predicates" | "skeletons" | "ground" | "navigate"
///   results    workers -> master  the job's kind, status "ok" | "failed"
///   workers    workers -> all     WorkerStatus every 0.5 s, keyed by worker id
#include <string>

namespace gtamp::service::topic {
inline constexpr const char* kSubmit = "submit";
inline constexpr const char* kControl = "control";
inline constexpr const char* kReplies = "replies";
inline constexpr const char* kProblems = "problems";
inline constexpr const char* kCancel = "cancel";
inline constexpr const char* kResults = "results";
inline constexpr const char* kWorkers = "workers";
inline std::string jobs(const std::string& worker) { return "jobs/" + worker; }
}  // namespace gtamp::service::topic

namespace gtamp::service {
/// Worker kinds and the job kind each serves.
inline constexpr const char* kPredicates = "predicates";
inline constexpr const char* kSolver = "solver";
inline constexpr const char* kGrounder = "grounder";
/// Whether a worker of `worker_kind` takes jobs of `job_kind` (solver workers also plan
/// navigation problems, CBTAMP).
inline bool serves(const std::string& worker_kind, const std::string& job_kind) {
  if (worker_kind == kPredicates) return job_kind == "predicates";
  if (worker_kind == kSolver) return job_kind == "skeletons" || job_kind == "navigate";
  return worker_kind == kGrounder && job_kind == "ground";
}
/// Seconds without a status sample after which a worker counts as gone.
inline constexpr double kWorkerTimeoutS = 2.0;
inline constexpr double kStatusPeriodS = 0.5;
/// Sends of one job (the first included) before its problem fails.
inline constexpr int kMaxAttempts = 3;
/// Seconds a daemon may take to stop cleanly after SIGINT or SIGTERM before it exits anyway.
inline constexpr double kStopTimeoutS = 10.0;

/// A short random hex id (for problem, job, worker and client ids).
std::string random_id(int chars = 8);
}  // namespace gtamp::service
