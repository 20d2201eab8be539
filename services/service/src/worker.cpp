#include "gtamp/service/worker.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <random>

#include "gtamp/core/error.hpp"
#include "gtamp/master/backend.hpp"
#include "gtamp/navigation/planner.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/service/codec.hpp"
#include "gtamp/service/protocol.hpp"

namespace gtamp::service {

std::string random_id(int chars) {
  static thread_local std::mt19937_64 rng{
      std::random_device{}() ^ static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count())};
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (int i = 0; i < chars; ++i) s += hex[rng() % 16];
  return s;
}

/// The problems published by masters, by problem id: the most recently used few. The DDS
/// thread only keeps a bundle's bytes; it is parsed on the worker's thread, by the first job
/// that needs it (a URDF parse on the receive thread would hold up every other sample).
class ProblemCache {
 public:
  struct Entry {
    std::shared_ptr<const Scene> scene;
    proto::PredicateTable predicates;
    bool has_predicates = false;
    std::string error;  ///< the problem does not load
  };

  explicit ProblemCache(Participant& p)
      : reader_(p, topic::kProblems, kState, [this](Envelope&& e) { add(std::move(e)); }) {}

  /// Waits until `until` for the problem (and, when asked, its predicate table); null when
  /// it does not come. Shared, not copied: a predicate table may be large.
  std::shared_ptr<const Entry> get(const std::string& id, bool need_predicates, const Deadline& until) {
    std::unique_lock lock(mutex_);
    for (;;) {
      if (auto it = slots_.find(id); it != slots_.end()) {
        it->second.last_used = ++uses_;
        if (!it->second.parsed) {
          const auto bytes = it->second.bytes;
          lock.unlock();
          auto parsed = std::make_shared<const Entry>(parse(id, *bytes));
          lock.lock();
          it = slots_.find(id);
          if (it == slots_.end() || it->second.bytes != bytes) continue;  // replaced meanwhile
          it->second.parsed = std::move(parsed);
        }
        const auto& e = it->second.parsed;
        if (!need_predicates || e->has_predicates || !e->error.empty()) return e;
      }
      if (until.expired()) return nullptr;
      changed_.wait_for(lock, std::chrono::milliseconds(100));
    }
  }

 private:
  struct Slot {
    std::shared_ptr<const std::string> bytes;
    std::uint64_t last_used = 0;
    std::shared_ptr<const Entry> parsed;
  };
  static constexpr std::size_t kKept = 64;

  static Entry parse(const std::string& id, const std::string& bytes) {
    proto::ProblemBundle bundle;
    Entry entry;
    if (!bundle.ParseFromString(bytes)) {
      entry.error = "the problem bundle does not parse";
      return entry;
    }
    try {
      entry.scene = std::make_shared<const Scene>(Scene::from_received(bundle.problem(), "problem " + id));
      entry.predicates = bundle.predicates();
      entry.has_predicates = bundle.predicates_known();
    } catch (const std::exception& ex) {
      entry.error = ex.what();
    }
    return entry;
  }

  void add(Envelope&& e) {
    auto bytes = std::make_shared<const std::string>(payload(e));
    std::lock_guard lock(mutex_);
    Slot& slot = slots_[e.problem_id()];
    slot.bytes = std::move(bytes);
    slot.last_used = ++uses_;
    slot.parsed.reset();
    if (slots_.size() > kKept)  // drop the least recently used problem
      slots_.erase(std::min_element(slots_.begin(), slots_.end(), [](const auto& a, const auto& b) {
        return a.second.last_used < b.second.last_used;
      }));
    changed_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, Slot> slots_;
  std::uint64_t uses_ = 0;
  Reader<Envelope> reader_;
};

Worker::Worker(Participant& participant, std::string kind, std::string id)
    : kind_(std::move(kind)),
      id_(std::move(id)),
      problems_(std::make_unique<ProblemCache>(participant)),
      results_(participant, topic::kResults, kStream),
      status_(participant, topic::kWorkers, kState) {
  jobs_ = std::make_unique<Reader<Envelope>>(participant, topic::jobs(id_), kStream, [this](Envelope&& e) {
    const auto job_kind = parse<JobKind>(e.kind());
    // Kept, so that the master hears of it through a failed result.
    if (!job_kind) spdlog::warn("worker {}: job {} has the unknown kind '{}'", id_, e.job_id(), e.kind());
    std::lock_guard lock(mutex_);
    if (is_cancelled(e)) return;
    if (!e.sender().empty()) on_master(e.sender());
    queue_.push_back({job_kind, std::move(e)});
    changed_.notify_all();
  });
  cancel_ = std::make_unique<Reader<Envelope>>(participant, topic::kCancel, kStream, [this](Envelope&& e) {
    std::lock_guard lock(mutex_);
    if (parse<BroadcastKind>(e.kind()) == BroadcastKind::kMaster) {
      if (!e.sender().empty()) on_master(e.sender());
      return;
    }
    // A cancel binds the jobs of the master that wrote it: a restarted master resumes a
    // problem under the same id, and the cancel its predecessor wrote when it stopped must not
    // drop the new jobs. (A cancel or job without a sender binds every master.)
    auto same_master = [&](const std::string& job_sender) {
      return e.sender().empty() || job_sender.empty() || job_sender == e.sender();
    };
    for (const std::string& cancelled_id : {e.problem_id(), e.job_id()})
      if (!cancelled_id.empty()) cancelled_.emplace_back(e.sender(), cancelled_id);
    while (cancelled_.size() > 1024) cancelled_.pop_front();
    std::erase_if(queue_, [&](const Job& queued) {
      const Envelope& j = queued.envelope;
      return same_master(j.sender()) && ((!e.problem_id().empty() && j.problem_id() == e.problem_id()) ||
                                         (!e.job_id().empty() && j.job_id() == e.job_id()));
    });
    if (same_master(current_master_) && ((!e.problem_id().empty() && e.problem_id() == current_problem_) ||
                                         (!e.job_id().empty() && e.job_id() == current_job_)))
      current_cancel_.cancel();
  });
  thread_ = std::thread([this] { loop(); });
  spdlog::info("worker {} ({}) up", id_, kind_);
}

void Worker::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    current_cancel_.cancel();
  }
  changed_.notify_all();
}

Worker::~Worker() {
  stop();
  thread_.join();
  jobs_.reset();
  cancel_.reset();
  WorkerStatus gone;
  gone.worker_id(id_);
  status_.unregister(gone);
}

void Worker::on_master(const std::string& incarnation) {
  master_heard_ = std::chrono::steady_clock::now();
  if (incarnation == master_) return;
  if (!master_.empty())
    spdlog::warn("worker {}: the master is now {} (was {}); dropping the jobs of the old one", id_, incarnation,
                 master_);
  master_ = incarnation;
  // Jobs of another incarnation belong to a master that is gone: nobody waits for them.
  std::erase_if(queue_, [&](const Job& queued) {
    return !queued.envelope.sender().empty() && queued.envelope.sender() != master_;
  });
  if (!current_master_.empty() && current_master_ != master_) current_cancel_.cancel();
}

void Worker::drop_jobs_of_a_silent_master() {
  // The master announces itself every kMasterAnnounceS; one not heard for much longer than
  // its participant lease is gone, and nobody waits for its jobs.
  constexpr auto kSilence = std::chrono::seconds(15);
  if (master_.empty() || std::chrono::steady_clock::now() - master_heard_ < kSilence) return;
  spdlog::warn("worker {}: master {} not heard for {} s; dropping its jobs", id_, master_, kSilence.count());
  std::erase_if(queue_, [&](const Job& queued) { return queued.envelope.sender() == master_; });
  if (current_master_ == master_) current_cancel_.cancel();
  master_.clear();
}

bool Worker::is_cancelled(const Envelope& job) const {
  return std::find_if(cancelled_.begin(), cancelled_.end(), [&](const auto& cancel) {
           const auto& [sender, id] = cancel;
           const bool same_master = sender.empty() || job.sender().empty() || sender == job.sender();
           return same_master && (id == job.problem_id() || id == job.job_id());
         }) != cancelled_.end();
}

void Worker::publish_status() {
  WorkerStatus s;
  s.worker_id(id_);
  s.kind(kind_);
  char host[256] = {};
  gethostname(host, sizeof(host) - 1);
  s.host(host);
  s.pid(static_cast<int>(getpid()));
  s.capacity(1);
  {
    std::lock_guard lock(mutex_);
    s.current_job(current_job_);
    s.current_problem(current_problem_);
    s.jobs_done(static_cast<int>(jobs_done_));
  }
  status_.write(s);  // never under mutex_: intra-process delivery runs other listeners on this thread
}

void Worker::loop() {
  auto next_status = std::chrono::steady_clock::now();
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      changed_.wait_until(lock, next_status, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      drop_jobs_of_a_silent_master();
      if (queue_.empty()) {
        lock.unlock();
        publish_status();
        next_status = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
        continue;
      }
      job = std::move(queue_.front());
      queue_.pop_front();
      current_job_ = job.envelope.job_id();
      current_problem_ = job.envelope.problem_id();
      current_master_ = job.envelope.sender();
      current_cancel_ = CancelToken();
    }
    publish_status();
    // Status keeps flowing while the job runs.
    std::mutex beat_mutex;
    std::condition_variable beat_stop;
    bool running = true;
    std::thread beat([&] {
      std::unique_lock beat_lock(beat_mutex);
      while (!beat_stop.wait_for(beat_lock, std::chrono::milliseconds(500), [&] { return !running; })) {
        beat_lock.unlock();
        {
          std::lock_guard lock(mutex_);
          drop_jobs_of_a_silent_master();  // cancels this job when its master is gone
        }
        publish_status();
        beat_lock.lock();
      }
    });
    CancelToken cancel;
    {
      std::lock_guard lock(mutex_);
      cancel = current_cancel_;
    }
    Envelope result = run_job(job, Deadline::never(cancel));
    {
      std::lock_guard beat_lock(beat_mutex);
      running = false;
    }
    beat_stop.notify_all();
    beat.join();
    bool cancelled = cancel.cancelled();
    {
      std::lock_guard lock(mutex_);
      current_job_.clear();
      current_problem_.clear();
      current_master_.clear();
      ++jobs_done_;
      if (stopping_) return;  // the master re-sends it elsewhere
    }
    if (!cancelled) results_.write(result);
    publish_status();
  }
}

namespace {

std::string navigate_job(const std::string& bytes, const Deadline& cancel_only) {
  proto::NavigationJob nj;
  if (!nj.ParseFromString(bytes)) throw InputError("job", "payload", "a navigate job that does not parse");
  nav::NavigationOptions options;
  options.seed = nj.seed();
  if (nj.max_iterations() > 0) options.max_iterations = nj.max_iterations();
  options.deadline = Deadline::in(nj.budget_s() > 0 ? nj.budget_s() : 60.0, cancel_only.token());
  const nav::NavigationResult result = nav::plan_navigation(nj.problem(), options);
  proto::NavigationJobReply reply;
  reply.set_found(result.found);
  reply.set_message(result.message);
  reply.set_reason(result.reason);
  *reply.mutable_plan() = result.plan;
  reply.set_seconds(result.timings.total);
  return reply.SerializeAsString();
}

/// The job's deadline: its budget when it has one, else only cancellation.
Deadline job_deadline(double budget_s, const Deadline& cancel_only) {
  return budget_s > 0 ? Deadline::in(budget_s, cancel_only.token()) : cancel_only;
}

std::string predicates_job(const Scene& scene, const std::string& bytes, const Deadline& cancel_only) {
  proto::PredicateJob pj;
  if (!pj.ParseFromString(bytes)) throw InputError("job", "payload", "a predicates job that does not parse");
  const int robot = scene.find_robot(pj.robot());
  if (robot < 0) throw InputError("job", "robot", "no robot '" + pj.robot() + "'");
  return robot_predicates(scene, robot, job_deadline(pj.budget_s(), cancel_only)).SerializeAsString();
}

std::string skeletons_job(const Scene& scene, const proto::PredicateTable& table, const std::string& bytes,
                          const Deadline& cancel_only) {
  proto::SkeletonJob sj;
  if (!sj.ParseFromString(bytes)) throw InputError("job", "payload", "a skeletons job that does not parse");
  const SkeletonBatch batch = solve_skeleton_batch(scene, table, {sj.targets().begin(), sj.targets().end()},
                                                   {sj.excluded().begin(), sj.excluded().end()},
                                                   job_deadline(sj.budget_s(), cancel_only), sj.limit());
  proto::SkeletonReply reply;
  for (const auto& s : batch.skeletons) *reply.add_skeletons() = skeleton_to_proto(s);
  return reply.SerializeAsString();
}

std::string ground_job(const Scene& scene, const proto::PredicateTable& table, const std::string& bytes,
                       const Deadline& cancel_only) {
  proto::GroundJob gj;
  if (!gj.ParseFromString(bytes)) throw InputError("job", "payload", "a ground job that does not parse");
  const Cmtg graph = build_cmtg(scene, table, {gj.targets().begin(), gj.targets().end()},
                                {gj.excluded().begin(), gj.excluded().end()});
  const Skeleton skeleton = skeleton_from_proto(gj.skeleton(), graph);
  Manipulator m(scene, gj.seed());
  const GroundedSequence future = sequence_from_plan(scene, gj.future(), &m);
  const GroundingResult g =
      ground_skeleton(scene, graph, skeleton, future, gj.seed(), job_deadline(gj.budget_s(), cancel_only));
  return grounding_to_proto(scene, g).SerializeAsString();
}

}  // namespace

std::string Worker::compute(JobKind kind, const Envelope& job, const Deadline& cancel_only) {
  if (kind == JobKind::kNavigate) return navigate_job(payload(job), cancel_only);  // a CBTAMP problem travels whole
  const bool need_predicates = kind != JobKind::kPredicates;
  auto entry = problems_->get(job.problem_id(), need_predicates, Deadline::in(10.0, cancel_only.token()));
  if (!entry) throw std::runtime_error("problem " + job.problem_id() + " was never published to this worker");
  if (!entry->error.empty()) throw std::runtime_error(entry->error);
  if (need_predicates && !entry->has_predicates)
    throw std::runtime_error("problem " + job.problem_id() + " has no predicate table yet");
  const Scene& scene = *entry->scene;
  switch (kind) {
    case JobKind::kPredicates: return predicates_job(scene, payload(job), cancel_only);
    case JobKind::kSkeletons: return skeletons_job(scene, entry->predicates, payload(job), cancel_only);
    case JobKind::kGround: return ground_job(scene, entry->predicates, payload(job), cancel_only);
    case JobKind::kNavigate: break;
  }
  throw std::logic_error("unreachable job kind");
}

Envelope Worker::run_job(const Job& job, const Deadline& cancel_only) {
  const Envelope& e = job.envelope;
  Envelope r;
  r.problem_id(e.problem_id());
  r.job_id(e.job_id());
  r.kind(e.kind());
  r.sender(id_);
  r.attempt(e.attempt());
  r.status(to_string(JobStatus::kFailed));
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (!job.kind) throw InputError("job", "kind", "'" + e.kind() + "' is not a job kind");
    set_payload(r, compute(*job.kind, e, cancel_only));
    r.status(to_string(JobStatus::kOk));
  } catch (const std::exception& ex) {
    r.message(ex.what());
    spdlog::warn("worker {}: job {} of problem {} failed: {}", id_, e.job_id(), e.problem_id(), ex.what());
  }
  spdlog::debug("worker {}: {} job {} in {:.3f} s", id_, e.kind(), e.job_id(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return r;
}

}  // namespace gtamp::service
