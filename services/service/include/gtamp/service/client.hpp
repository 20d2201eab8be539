#pragma once
/// A client of the planning service: submits problems to the master, follows their
/// progress, asks for status, cancels, and lists the workers.
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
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
  /// Sends a problem; returns its id. Call wait_for_master first.
  std::string submit(const proto::SubmitRequest& request);
  /// Sends a navigation (CBTAMP) problem; returns its id.
  std::string submit_navigation(const proto::NavigationJob& job);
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
  std::string send(const std::string& name, SubmitKind kind, const std::string& bytes);
  /// Sends a control request about `problem` (re-sent each second) until a reply of the
  /// kind `answer` comes; nothing after `seconds`.
  std::optional<Reply> request(const std::string& problem, ControlKind kind, ReplyKind answer, double seconds);
  void on_reply(const Envelope& e);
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
