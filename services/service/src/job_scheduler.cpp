#include "gtamp/service/job_scheduler.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "gtamp/service/protocol.hpp"

namespace gtamp::service {

JobScheduler::JobScheduler(Now now) : now_(std::move(now)) {}

double JobScheduler::since(Clock::time_point t) const { return std::chrono::duration<double>(now_() - t).count(); }

std::string JobScheduler::add(JobKind kind, const std::string& problem, std::string payload, JobCallback done) {
  const std::string id = to_string(kind) + "-" + random_id(12);
  std::lock_guard lock(mutex_);
  Job& j = jobs_[id];
  j.kind = kind;
  j.problem = problem;
  j.payload = std::move(payload);
  j.done = std::move(done);
  queue_.push_back(id);
  changed_.notify_all();
  return id;
}

std::vector<JobCallback> JobScheduler::cancel(const std::string& problem, const std::string& job) {
  std::vector<JobCallback> calls;
  std::lock_guard lock(mutex_);
  for (auto it = jobs_.begin(); it != jobs_.end();) {
    if ((job.empty() && it->second.problem == problem) || it->first == job) {
      if (!it->second.worker.empty()) workers_[it->second.worker].jobs.erase(it->first);
      calls.push_back(std::move(it->second.done));
      std::erase(queue_, it->first);
      it = jobs_.erase(it);
    } else {
      ++it;
    }
  }
  return calls;
}

void JobScheduler::on_status(const std::string& worker, const std::string& kind, const std::string& host, long pid,
                             int capacity) {
  std::lock_guard lock(mutex_);
  WorkerInfo& w = workers_[worker];
  const std::string incarnation = host + ":" + std::to_string(pid);
  if (w.kind.empty()) {
    spdlog::info("master: worker {} ({}) on {} pid {} joined", worker, kind, host, pid);
  } else if (w.incarnation != incarnation) {
    // Restarted under the same id before it counted as gone: the old process's jobs died with it.
    spdlog::warn("master: worker {} restarted (now {}); re-sending its {} jobs", worker, incarnation, w.jobs.size());
    requeue(w, "worker " + worker + " restarted");
  }
  w.incarnation = incarnation;
  w.kind = kind;
  w.capacity = std::max(1, capacity);
  w.last_seen = now_();
  changed_.notify_all();
}

std::optional<std::pair<JobCallback, JobOutcome>> JobScheduler::on_result(const std::string& job,
                                                                          const std::string& sender, int attempt,
                                                                          bool ok, const std::string& message,
                                                                          const std::string& payload) {
  std::lock_guard lock(mutex_);
  auto it = jobs_.find(job);
  if (it == jobs_.end()) return std::nullopt;  // a duplicate, or a cancelled job
  // An earlier attempt's late result, or a second copy of one already counted.
  if (it->second.worker != sender || attempt != it->second.attempts) return std::nullopt;
  Job& j = it->second;
  workers_[j.worker].jobs.erase(job);
  JobOutcome outcome;
  if (!ok) {
    j.last_error = message;
    j.worker.clear();
    if (j.attempts < kMaxAttempts) {
      spdlog::warn("master: job {} failed on {} (attempt {}): {}; retrying", job, sender, j.attempts, message);
      queue_.push_front(job);
      changed_.notify_all();
      return std::nullopt;
    }
    outcome = {false, "", "failed " + std::to_string(j.attempts) + " times, last on " + sender + ": " + message};
  } else {
    outcome = {true, payload, ""};
  }
  auto call = std::move(j.done);
  jobs_.erase(it);
  changed_.notify_all();
  return std::make_pair(std::move(call), std::move(outcome));
}

void JobScheduler::requeue_job(const std::string& id, const std::string& why) {
  auto j = jobs_.find(id);
  if (j == jobs_.end()) return;
  j->second.worker.clear();
  j->second.last_error = why;
  queue_.push_front(id);
  changed_.notify_all();
}

void JobScheduler::requeue(WorkerInfo& w, const std::string& why) {
  for (const auto& id : w.jobs) requeue_job(id, why);
  w.jobs.clear();
}

std::vector<std::string> JobScheduler::expire() {
  std::vector<std::string> gone;
  std::lock_guard lock(mutex_);
  for (auto it = workers_.begin(); it != workers_.end();) {
    if (since(it->second.last_seen) <= kWorkerTimeoutS) {
      ++it;
      continue;
    }
    spdlog::warn("master: worker {} gone (no status for {:.1f} s); re-sending its {} jobs", it->first,
                 since(it->second.last_seen), it->second.jobs.size());
    requeue(it->second, "worker " + it->first + " went away");
    gone.push_back(it->first);
    it = workers_.erase(it);
  }
  return gone;
}

std::vector<std::string> JobScheduler::workers() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> ids;
  for (const auto& [id, w] : workers_) ids.push_back(id);
  return ids;
}

bool JobScheduler::has_worker(const std::string& worker) const {
  std::lock_guard lock(mutex_);
  return workers_.count(worker) > 0;
}

int JobScheduler::count(const std::string& kind, const std::set<std::string>& reachable) const {
  std::lock_guard lock(mutex_);
  int n = 0;
  for (const auto& [id, w] : workers_)
    if (w.kind == kind && reachable.count(id)) ++n;
  return n;
}

std::vector<JobSend> JobScheduler::assign(const std::set<std::string>& reachable, Completions& finished) {
  std::vector<JobSend> sends;
  std::lock_guard lock(mutex_);
  for (auto q = queue_.begin(); q != queue_.end();) {
    auto j = jobs_.find(*q);
    if (j == jobs_.end()) {
      q = queue_.erase(q);
      continue;
    }
    Job& job = j->second;
    if (job.attempts >= kMaxAttempts) {
      finished.push_back(
          {std::move(job.done),
           {false, "", "gave up after " + std::to_string(job.attempts) + " attempts: " + job.last_error}});
      jobs_.erase(j);
      q = queue_.erase(q);
      continue;
    }
    WorkerInfo* best = nullptr;
    std::string best_id;
    for (auto& [id, w] : workers_)
      if (serves(w.kind, job.kind) && reachable.count(id) && static_cast<int>(w.jobs.size()) < w.capacity &&
          (!best || w.jobs.size() < best->jobs.size()))
        best = &w, best_id = id;
    if (!best) {
      ++q;
      continue;
    }
    ++job.attempts;
    job.worker = best_id;
    best->jobs.insert(*q);
    sends.push_back({*q, best_id, job.kind, job.problem, job.payload, job.attempts});
    q = queue_.erase(q);
  }
  return sends;
}

void JobScheduler::send_failed(const std::string& job, const std::string& worker) {
  std::lock_guard lock(mutex_);
  auto j = jobs_.find(job);
  if (j == jobs_.end() || j->second.worker != worker) return;  // re-sent or done meanwhile
  if (auto wi = workers_.find(worker); wi != workers_.end()) wi->second.jobs.erase(job);
  requeue_job(job, "sending it to " + worker + " failed");
}

bool JobScheduler::wait(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout);
  return !stopping_;
}

void JobScheduler::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
}

}  // namespace gtamp::service
