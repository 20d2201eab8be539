#include "gtamp/master/backend.hpp"

#include <algorithm>
#include <exception>

namespace gtamp {

SkeletonBatch solve_skeleton_batch(const Scene& scene, const proto::PredicateTable& predicates,
                                   const std::vector<int>& targets, const std::vector<int>& excluded,
                                   const Deadline& deadline, int limit) {
  SkeletonBatch batch;
  batch.graph = std::make_shared<const Cmtg>(build_cmtg(scene, predicates, targets, excluded));
  batch.excluded = excluded;
  SkeletonOptions options;
  options.max_time_steps = scene.settings().max_time_steps;
  options.max_skeletons = limit > 0 ? std::min(limit, scene.settings().max_skeletons) : scene.settings().max_skeletons;
  options.deadline = deadline;
  batch.skeletons = solve_skeletons(*batch.graph, options);
  return batch;
}

LocalBackend::LocalBackend(const Scene& scene, const proto::PredicateTable& predicates, int threads)
    : scene_(scene), predicates_(predicates), threads_(std::max(1, threads)) {
  if (threads_ > 1)
    for (int i = 0; i < threads_; ++i) workers_.emplace_back([this] { work(); });
}

LocalBackend::~LocalBackend() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;  // queued jobs are dropped; running ones end by their deadline
  }
  changed_.notify_all();
  for (auto& t : workers_) t.join();
}

SkeletonBatch LocalBackend::skeletons(const std::vector<int>& targets, const std::vector<int>& excluded,
                                      const Deadline& deadline, int limit) {
  return solve_skeleton_batch(scene_, predicates_, targets, excluded, deadline, limit);
}

void LocalBackend::start(int ticket, GroundingJob job, const Deadline& deadline) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back({ticket, std::move(job), deadline});
  }
  changed_.notify_all();
}

GroundingDone LocalBackend::run(const Pending& p) const {
  GroundingDone done;
  done.ticket = p.ticket;
  try {
    done.result = ground_skeleton(scene_, *p.job.graph, p.job.skeleton, *p.job.future, p.job.seed, p.deadline);
  } catch (const std::exception& e) {
    done.error = e.what();
  }
  return done;
}

void LocalBackend::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    Pending p = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    GroundingDone done = run(p);
    lock.lock();
    done_.push_back(std::move(done));
    changed_.notify_all();
  }
}

std::optional<GroundingDone> LocalBackend::wait(const Deadline& deadline) {
  if (workers_.empty()) {  // one thread: run the oldest job right here
    std::unique_lock lock(mutex_);
    if (queue_.empty()) return std::nullopt;
    Pending p = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    return run(p);
  }
  std::unique_lock lock(mutex_);
  while (done_.empty()) {
    if (deadline.expired()) return std::nullopt;
    changed_.wait_for(lock, std::chrono::milliseconds(20));
  }
  GroundingDone done = std::move(done_.front());
  done_.pop_front();
  return done;
}

}  // namespace gtamp
