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
#include "navigation.pb.h"
#include "gtamp/service/dds.hpp"

namespace gtamp::service {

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
  std::optional<Envelope> next_reply(const std::string& problem, double seconds);
  /// Follows `problem` to its final reply (plan, no_plan, error or cancelled), handing
  /// progress replies to `on_progress`; nothing when `seconds` pass first.
  std::optional<Envelope> wait(const std::string& problem, double seconds,
                               const std::function<void(const Envelope&)>& on_progress = {});
  /// The master's view of one problem (or all, for ""), or nothing after `seconds`.
  std::optional<proto::StatusReply> status(const std::string& problem, double seconds);
  /// Asks the master to cancel and waits for its "cancel_ack" (status "ok", or
  /// "unknown_problem" for an id it does not know); nothing after `seconds`. The final
  /// "cancelled" reply follows through `wait`.
  std::optional<Envelope> cancel(const std::string& problem, double seconds);
  /// Workers heard from within `seconds` (the latest status of each).
  std::vector<WorkerStatus> workers(double seconds);

 private:
  Participant& participant_;
  std::string id_;
  std::string send(const std::string& name, const std::string& kind, const std::string& bytes);
  /// Sends a control request about `problem` (re-sent each second) until a reply of one
  /// of the kinds `answers` comes; nothing after `seconds`.
  std::optional<Envelope> request(const std::string& problem, const std::string& kind,
                                  const std::set<std::string>& answers, double seconds);
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Envelope> replies_;
  /// Submissions with no reply yet, re-sent each second while a reply is awaited: a reply
  /// written before the master's writer matched this client's reader is lost.
  std::map<std::string, Envelope> unanswered_;
  std::set<std::string> finished_;  ///< problems whose final reply came
  Writer<Envelope> submit_, control_;
  std::unique_ptr<Reader<Envelope>> reader_;
};

/// True for the replies that end a problem.
bool is_final(const Envelope& reply);

}  // namespace gtamp::service
