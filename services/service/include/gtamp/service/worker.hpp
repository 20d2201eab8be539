#pragma once
/// A worker of the planning service: takes jobs of its kind from its own topic, one at a
/// time, computes them with the planning core and writes the result; announces itself and
/// what it is doing every 0.5 s.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "gtamp/core/deadline.hpp"
#include "gtamp/service/dds.hpp"
#include "gtamp/service/protocol.hpp"

namespace gtamp::service {

class ProblemCache;

class Worker {
 public:
  /// `kind` is kPredicates, kSolver or kGrounder; `id` must be unique in the cluster.
  Worker(Participant& participant, std::string kind, std::string id);
  ~Worker();  ///< stops (see stop()) and waits for the worker's thread
  /// Takes no more jobs; the running one is cancelled and its result is not sent (the
  /// master re-sends it). Stopping every worker of a process first makes its stop quick.
  void stop();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;
  const std::string& id() const { return id_; }

 private:
  void loop();
  void publish_status();
  /// A received job; `kind` is empty for a kind this worker does not know (it fails).
  struct Job {
    std::optional<JobKind> kind;
    Envelope envelope;
  };
  /// The result envelope of `job` (status ok with the result, or failed with the error).
  Envelope run_job(const Job& job, const Deadline& cancel_only);
  /// The result payload of a job of a known kind; throws what the job throws.
  std::string compute(JobKind kind, const Envelope& job, const Deadline& cancel_only);

  std::string kind_, id_;
  std::unique_ptr<ProblemCache> problems_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> queue_;
  std::string current_job_, current_problem_;
  CancelToken current_cancel_;
  /// Recent cancels (problem or job ids): a job sent before a cancel may arrive after it,
  /// since jobs and cancels travel on different topics.
  /// (the cancelling master's incarnation, a problem or job id)
  std::deque<std::pair<std::string, std::string>> cancelled_;
  bool is_cancelled(const Envelope& job) const;
  /// A master incarnation heard from (a job's sender, or its announcement on the cancel
  /// topic): when it is new, the jobs of the previous one are dropped and the running one is
  /// cancelled. Called with mutex_ held.
  void on_master(const std::string& incarnation);
  /// Drops the queued and running jobs of a master not heard for 15 s (mutex_ held).
  void drop_jobs_of_a_silent_master();
  std::string master_;                                  ///< the latest master incarnation heard ("" = none yet)
  std::chrono::steady_clock::time_point master_heard_;  ///< when master_ was last heard
  std::string current_master_;                          ///< the incarnation that sent the running job
  long jobs_done_ = 0;
  bool stopping_ = false;
  Writer<Envelope> results_;
  Writer<WorkerStatus> status_;
  std::unique_ptr<Reader<Envelope>> jobs_, cancel_;
  std::thread thread_;
};

}  // namespace gtamp::service
