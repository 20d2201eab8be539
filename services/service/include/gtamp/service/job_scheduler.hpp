#pragma once
/// The master's job scheduling, with no DDS: the queue, worker leases, retries and re-sends.
/// The dispatcher (master.cpp) does the DDS I/O around it and runs the callbacks it hands back
/// once no lock is held.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "gtamp/service/protocol.hpp"

namespace gtamp::service {

/// What a job came to: `ok` with the result payload, or the error of its last attempt
/// (`cancelled` when the job was dropped by a cancel).
struct JobOutcome {
  bool ok = false;
  std::string payload, error;
  bool cancelled = false;
};
using JobCallback = std::function<void(JobOutcome)>;
/// Callbacks with their outcomes, to be called by the caller without any lock held.
using Completions = std::vector<std::pair<JobCallback, JobOutcome>>;

/// One send of a job to a worker (attempt counts from 1).
struct JobSend {
  std::string job, worker;
  JobKind kind = JobKind::kPredicates;
  std::string problem, payload;
  int attempt = 0;
};

/// Sends jobs to idle workers of the right kind, re-queues the jobs of a worker that went
/// silent (no status for kWorkerTimeoutS) or restarted, retries failed jobs up to
/// kMaxAttempts, and counts each result once. Thread-safe.
class JobScheduler {
 public:
  using Clock = std::chrono::steady_clock;
  using Now = std::function<Clock::time_point()>;
  explicit JobScheduler(Now now = Clock::now);

  /// Queues a job; returns its id.
  std::string add(JobKind kind, const std::string& problem, std::string payload, JobCallback done);
  /// Drops the jobs of `problem` (or only job `job` when not empty); returns their callbacks.
  std::vector<JobCallback> cancel(const std::string& problem, const std::string& job = "");
  /// A worker's status sample: joins it, renews its lease, re-queues its jobs when it restarted
  /// (another host or pid behind the id).
  void on_status(const std::string& worker, const std::string& kind, const std::string& host, long pid, int capacity);
  /// A result of job `job` attempt `attempt` from `sender`. Duplicates, late results of earlier
  /// attempts and results of cancelled jobs are ignored; a failure is retried while attempts
  /// are left. Returns the callback to run when the job is finished.
  std::optional<std::pair<JobCallback, JobOutcome>> on_result(const std::string& job, const std::string& sender,
                                                              int attempt, bool ok, const std::string& message,
                                                              const std::string& payload);
  /// Drops the workers whose lease ran out and re-queues their jobs; returns their ids.
  std::vector<std::string> expire();
  /// The workers within their lease.
  std::vector<std::string> workers() const;
  bool has_worker(const std::string& worker) const;
  /// Workers of `kind` among `reachable`.
  int count(const std::string& kind, const std::set<std::string>& reachable) const;
  /// Hands queued jobs to idle workers in `reachable` (the least busy first); jobs out of
  /// attempts finish with an error, appended to `finished`.
  std::vector<JobSend> assign(const std::set<std::string>& reachable, Completions& finished);
  /// A send that did not go out: the job goes back to the front of the queue, unless it was
  /// re-sent or finished meanwhile.
  void send_failed(const std::string& job, const std::string& worker);
  /// Waits up to `timeout` for a change; false once stop() was called.
  bool wait(std::chrono::milliseconds timeout);
  void stop();

 private:
  struct Job {
    JobKind kind = JobKind::kPredicates;
    std::string problem, payload, worker;
    int attempts = 0;
    std::string last_error;
    JobCallback done;
  };
  struct WorkerInfo {
    std::string kind, incarnation;  ///< incarnation: host and pid of the process behind the id
    Clock::time_point last_seen;
    int capacity = 1;
    std::set<std::string> jobs;
  };
  double since(Clock::time_point t) const;
  void requeue_job(const std::string& id, const std::string& why);  // mutex_ held
  void requeue(WorkerInfo& w, const std::string& why);              // mutex_ held

  Now now_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, Job> jobs_;
  std::deque<std::string> queue_;
  std::map<std::string, WorkerInfo> workers_;
  bool stopping_ = false;
};

}  // namespace gtamp::service
