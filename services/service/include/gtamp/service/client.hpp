#pragma once
/// A client of the planning service: submits problems to the master, follows their
/// progress, asks for status and stored results, cancels, and lists the workers. While it
/// lives, a thread renews the lease of every problem it submitted that has not ended (every
/// kRenewPeriodS) and re-sends a submission that heard nothing for kResendSilenceS (its master
/// may have restarted). Only replies addressed to this client about problems it submitted or
/// asked about are taken.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "gtamp.pb.h"
#include "gtamp/service/dds.hpp"
#include "gtamp/service/protocol.hpp"
#include "navigation.pb.h"

namespace gtamp::service {

/// A reply of the master, its kind and status parsed on receipt.
struct Reply {
  ReplyKind kind = ReplyKind::kError;
  ReplyStatus status = ReplyStatus::kOk;
  std::string problem_id, message;
  std::string payload;  ///< Protobuf bytes of the kind's message (SearchReport, StatusReply, ...)
};

class Client {
 public:
  explicit Client(Participant& participant);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;
  const std::string& id() const { return id_; }

  /// Waits up to `seconds` until a master is matched both ways; false when none is.
  bool wait_for_master(double seconds);
  /// Sends a problem; returns its id. Call wait_for_master first. A `detached` problem runs
  /// on when this client goes away; any other is cancelled by the master once this client's
  /// lease renewals stop for kLeaseS.
  std::string submit(const proto::SubmitRequest& request, bool detached = false);
  /// Sends a navigation (CBTAMP) problem; returns its id.
  std::string submit_navigation(const proto::NavigationJob& job, bool detached = false);
  /// What the master's store holds of `problem` (its status, and its final reply once it is
  /// finished), asked by anyone; nothing after `seconds`. The reply's status is
  /// kUnknownProblem for an id the master does not know (payload empty).
  std::optional<Reply> result(const std::string& problem, double seconds);
  /// The next reply about `problem` (any kind), or nothing after `seconds`.
  std::optional<Reply> next_reply(const std::string& problem, double seconds);
  /// Follows `problem` to its final reply (plan, no_plan, error or cancelled), handing
  /// progress replies to `on_progress`; nothing when `seconds` pass first.
  std::optional<Reply> wait(const std::string& problem, double seconds,
                            const std::function<void(const Reply&)>& on_progress = {});
  /// The master's view of one problem (or all, for ""), or nothing after `seconds`.
  std::optional<proto::StatusReply> status(const std::string& problem, double seconds);
  /// Asks the master to cancel and waits for its kCancelAck (status kOk, or kUnknownProblem
  /// for an id it does not know); nothing after `seconds`. The final kCancelled reply
  /// follows through `wait`.
  std::optional<Reply> cancel(const std::string& problem, double seconds);
  /// Workers heard from within `seconds` (the latest status of each).
  std::vector<WorkerStatus> workers(double seconds);

 private:
  Participant& participant_;
  std::string id_;
  std::string send(const std::string& name, SubmitKind kind, const std::string& bytes, bool detached);
  /// Sends a control request about `problem` (re-sent each second) until a reply of the
  /// kind `answer` comes; nothing after `seconds`.
  std::optional<Reply> request(const std::string& problem, ControlKind kind, ReplyKind answer, double seconds);
  void on_reply(const Envelope& e);
  /// The lease and re-send thread.
  void keep();
  /// A submitted problem whose final reply has not come.
  struct Open {
    Envelope submission;
    std::chrono::steady_clock::time_point heard, renewed, resent;
    bool resend_now = false;  ///< the master said it does not know the problem
  };
  std::map<std::string, Open> open_;
  std::set<std::string> mine_;  ///< problems submitted or asked about ("" for all-problem status)
  bool stopping_ = false;
  std::thread keeper_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Reply> replies_;
  /// Submissions with no reply yet, re-sent each second while a reply is awaited: a reply
  /// written before the master's writer matched this client's reader is lost.
  std::map<std::string, Envelope> unanswered_;
  std::set<std::string> finished_;  ///< problems whose final reply came
  Writer<Envelope> submit_, control_;
  std::unique_ptr<Reader<Envelope>> reader_;
};

}  // namespace gtamp::service
