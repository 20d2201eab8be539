#pragma once
/// Topic names and message kinds of the planning service (all under "gtamp/<cluster>/").
///
///   submit     client -> master   SubmitKind: "submit" (SubmitRequest) or "submit_nav" (NavigationJob);
///                                 message "detached": the problem runs on without its client's lease
///   control    client -> master   ControlKind: "cancel" | "status" | "renew" (the lease of a problem the
///                                 client waits for) | "result" (the final reply of a problem, for anyone)
///   replies    master -> clients  ReplyKind: "accepted" | "progress" | "plan" | "no_plan" | "error" | "cancelled"
///                                 | "status" | "cancel_ack" | "renew_ack" | "result" (StoredResult), each
///                                 with a ReplyStatus
///   problems   master -> workers  BroadcastKind "problem": ProblemBundle, keyed by problem id, transient-local
///   cancel     master -> workers  BroadcastKind "cancel": a problem id, or a job id; BroadcastKind "master":
///                                 the master's incarnation (sender "master-<id>"), every kMasterAnnounceS;
///                                 jobs carry it too, and a worker drops the jobs of any other incarnation
///   jobs/<id>  master -> one worker  JobKind: "predicates" | "skeletons" | "ground" | "navigate"
///   results    workers -> master  the job's kind, JobStatus "ok" | "failed"
///   workers    workers -> all     WorkerStatus every 0.5 s, keyed by worker id
///
/// The envelope carries kinds and statuses as text (`to_string`); a receiver turns them into
/// the enums once (`parse`) and drops, with a warning, what it does not know.
#include <array>
#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

#include "gtamp.pb.h"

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

/// Submissions on the submit topic.
enum class SubmitKind { kProblem, kNavigation };
/// Requests on the control topic.
enum class ControlKind { kCancel, kStatus, kRenew, kResult };
/// What the master writes on the problems topic and the cancel topic.
enum class BroadcastKind { kProblem, kCancel, kMaster };
/// Replies of the master to a client.
enum class ReplyKind {
  kAccepted,
  kProgress,
  kPlan,
  kNoPlan,
  kError,
  kCancelled,
  kStatus,
  kCancelAck,
  kRenewAck,
  kResult
};
/// The status of a reply: kOk for accepted, plan, status and cancel_ack; for progress the
/// phase (kPredicates, kImproved, kSearching); kNavigation for the plan and no_plan of a
/// navigation problem; kNoPlan, kBadInput, kFailed, kCancelled, kUnknownProblem otherwise.
enum class ReplyStatus {
  kOk,
  kPredicates,
  kImproved,
  kSearching,
  kNavigation,
  kNoPlan,
  kBadInput,
  kFailed,
  kCancelled,
  kUnknownProblem
};
/// Jobs sent to workers; a result repeats its job's kind.
enum class JobKind { kPredicates, kSkeletons, kGround, kNavigate };
/// The status of a result.
enum class JobStatus { kOk, kFailed };

/// The text of each value of an enum, indexed by the value: on the wire for the kinds and
/// statuses, for users for proto::RunState and proto::NoPlanReason. One specialisation per enum.
template <class E>
struct EnumText;

template <>
struct EnumText<SubmitKind> {
  static constexpr std::array<std::string_view, 2> texts{"submit", "submit_nav"};
};
template <>
struct EnumText<ControlKind> {
  static constexpr std::array<std::string_view, 4> texts{"cancel", "status", "renew", "result"};
};
template <>
struct EnumText<BroadcastKind> {
  static constexpr std::array<std::string_view, 3> texts{"problem", "cancel", "master"};
};
template <>
struct EnumText<ReplyKind> {
  static constexpr std::array<std::string_view, 10> texts{"accepted",  "progress", "plan",       "no_plan",   "error",
                                                          "cancelled", "status",   "cancel_ack", "renew_ack", "result"};
};
template <>
struct EnumText<ReplyStatus> {
  static constexpr std::array<std::string_view, 10> texts{"ok",         "predicates",     "improved",  "searching",
                                                          "navigation", "no_plan",        "bad_input", "failed",
                                                          "cancelled",  "unknown_problem"};
};
template <>
struct EnumText<JobKind> {
  static constexpr std::array<std::string_view, 4> texts{"predicates", "skeletons", "ground", "navigate"};
};
template <>
struct EnumText<JobStatus> {
  static constexpr std::array<std::string_view, 2> texts{"ok", "failed"};
};
template <>
struct EnumText<proto::RunState> {
  static constexpr std::array<std::string_view, 7> texts{"unknown", "queued", "predicates", "search",
                                                         "done",    "failed", "cancelled"};
  static_assert(texts.size() == proto::RunState_ARRAYSIZE);
};
template <>
struct EnumText<proto::NoPlanReason> {
  static constexpr std::array<std::string_view, 11> texts{"none",
                                                          "no task skeleton",
                                                          "every branch tried",
                                                          "time budget ran out",
                                                          "cancelled",
                                                          "roadmap does not connect",
                                                          "no conflict-free plan",
                                                          "goal cut off from its robots",
                                                          "goal object out of reach",
                                                          "no working handover",
                                                          "blocked by an object no robot can move"};
  static_assert(texts.size() == proto::NoPlanReason_ARRAYSIZE);
};

template <class E>
concept TextEnum = requires {
  EnumText<E>::texts;
};

/// The text of `value` ("unknown <n>" for a value out of range).
template <TextEnum E>
std::string to_string(E value) {
  const auto& texts = EnumText<E>::texts;
  const auto i = static_cast<std::size_t>(value);
  return i < texts.size() ? std::string(texts[i]) : "unknown " + std::to_string(i);
}

/// The value whose text is `text`; nothing for a text of no value.
template <TextEnum E>
std::optional<E> parse(std::string_view text) {
  const auto& texts = EnumText<E>::texts;
  for (std::size_t i = 0; i < texts.size(); ++i)
    if (texts[i] == text) return static_cast<E>(i);
  return std::nullopt;
}

/// Writes the text of `value` (for logs and test messages).
template <TextEnum E>
std::ostream& operator<<(std::ostream& os, E value) {
  return os << to_string(value);
}

/// True for the replies that end a problem.
inline bool is_final(ReplyKind kind) {
  return kind == ReplyKind::kPlan || kind == ReplyKind::kNoPlan || kind == ReplyKind::kError ||
         kind == ReplyKind::kCancelled;
}

/// Worker kinds.
inline constexpr const char* kPredicates = "predicates";
inline constexpr const char* kSolver = "solver";
inline constexpr const char* kGrounder = "grounder";
/// Whether a worker of `worker_kind` takes jobs of `job` (solver workers also plan
/// navigation problems, CBTAMP).
inline bool serves(const std::string& worker_kind, JobKind job) {
  switch (job) {
    case JobKind::kPredicates: return worker_kind == kPredicates;
    case JobKind::kSkeletons:
    case JobKind::kNavigate: return worker_kind == kSolver;
    case JobKind::kGround: return worker_kind == kGrounder;
  }
  return false;
}
/// Seconds without a status sample after which a worker counts as gone.
inline constexpr double kWorkerTimeoutS = 2.0;
inline constexpr double kStatusPeriodS = 0.5;
/// Sends of one job (the first included) before its problem fails.
inline constexpr int kMaxAttempts = 3;
/// Seconds between a waiting client's lease renewals, and the lease: a problem whose client
/// (not detached) renews nothing for kLeaseS is cancelled.
inline constexpr double kRenewPeriodS = 2.0;
inline constexpr double kLeaseS = 10.0;
/// Seconds without any reply about a problem after which a waiting client re-sends its
/// submission (the master may have restarted; a re-sent submission counts once).
inline constexpr double kResendSilenceS = 5.0;
/// Seconds between the master's announcements of its incarnation to the workers.
inline constexpr double kMasterAnnounceS = 1.0;
/// Seconds a daemon may take to stop cleanly after SIGINT or SIGTERM before it exits anyway.
inline constexpr double kStopTimeoutS = 10.0;

/// A short random hex id (for problem, job, worker and client ids).
std::string random_id(int chars = 8);
}  // namespace gtamp::service
