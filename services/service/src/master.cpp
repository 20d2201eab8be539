#include "gtamp/service/master.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "gtamp/core/error.hpp"
#include "gtamp/master/backend.hpp"
#include "gtamp/master/mcts.hpp"
#include "gtamp/navigation/problem.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/service/client.hpp"
#include "gtamp/service/codec.hpp"
#include "gtamp/service/job_scheduler.hpp"
#include "gtamp/service/job_store.hpp"
#include "gtamp/service/protocol.hpp"
#include "gtamp/service/submission_check.hpp"

namespace gtamp::service {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The DDS side of job dispatch: worker status and results in, jobs and cancels out, one
/// writer per worker; the scheduling itself is the JobScheduler's.
class Dispatcher {
 public:
  Dispatcher(Participant& p, std::string incarnation)
      : participant_(p),
        incarnation_(std::move(incarnation)),
        cancel_(p, topic::kCancel, kStream),
        results_(p, topic::kResults, kStream, [this](Envelope&& e) { on_result(std::move(e)); }),
        status_(p, topic::kWorkers, kState, [this](WorkerStatus&& s) { on_status(std::move(s)); }),
        thread_([this] { loop(); }) {}

  ~Dispatcher() {
    scheduler_.stop();
    thread_.join();
  }

  /// Queues a job; `done` is called once, on another thread.
  std::string add(JobKind kind, const std::string& problem, std::string payload, JobCallback done) {
    return scheduler_.add(kind, problem, std::move(payload), std::move(done));
  }

  /// Drops the jobs of a problem (or one job); their callbacks get "cancelled".
  void cancel(const std::string& problem, const std::string& job = "") {
    auto calls = scheduler_.cancel(problem, job);
    Envelope e;
    e.problem_id(job.empty() ? problem : "");
    e.job_id(job);
    e.kind(to_string(BroadcastKind::kCancel));
    e.sender(incarnation_);
    cancel_.write(e);
    for (auto& c : calls) c({false, "", "cancelled", true});
  }

  int live_workers(const std::string& kind) {
    std::set<std::string> with_writer;
    {
      std::lock_guard lock(writers_mutex_);
      for (const auto& [id, w] : writers_) with_writer.insert(id);
    }
    return scheduler_.count(kind, with_writer);
  }

 private:
  void on_status(WorkerStatus&& s) {
    scheduler_.on_status(s.worker_id(), s.kind(), s.host(), s.pid(), static_cast<int>(s.capacity()));
  }

  void on_result(Envelope&& e) {
    const auto status = parse<JobStatus>(e.status());
    if (!status) {
      spdlog::warn("master: result of job {} from {} has the unknown status '{}'; dropped", e.job_id(), e.sender(),
                   e.status());
      return;
    }
    const bool ok = *status == JobStatus::kOk;
    auto done = scheduler_.on_result(e.job_id(), e.sender(), e.attempt(), ok, e.message(), ok ? payload(e) : "");
    if (done) done->first(std::move(done->second));
  }

  /// DDS calls (writes, and making or deleting writers) are made without a lock held:
  /// listeners take the scheduler's lock on DDS threads (the writing thread, for intra-process
  /// delivery).
  void loop() {
    auto announce = Clock::now() - std::chrono::seconds(10);
    while (scheduler_.wait(std::chrono::milliseconds(50))) {
      if (since(announce) >= kMasterAnnounceS) {
        // Workers still busy with a job of an earlier master (one that died) drop it on hearing this.
        Envelope e;
        e.kind(to_string(BroadcastKind::kMaster));
        e.sender(incarnation_);
        cancel_.write(e);
        announce = Clock::now();
      }
      std::map<std::string, std::shared_ptr<Writer<Envelope>>> writers;
      // Writers of gone workers are deleted after the locks are released: deleting one waits
      // for the DDS receive thread, which may be waiting for the scheduler's lock in on_status
      // (a deadlock).
      std::vector<std::shared_ptr<Writer<Envelope>>> retired;
      std::vector<std::string> need_writer;
      const auto gone = scheduler_.expire();  // only this thread removes workers
      const auto live = scheduler_.workers();
      {
        std::lock_guard lock(writers_mutex_);
        for (const auto& id : gone)
          if (auto it = writers_.find(id); it != writers_.end()) {
            retired.push_back(std::move(it->second));
            writers_.erase(it);
          }
        for (const auto& id : live) {
          if (auto it = writers_.find(id); it != writers_.end())
            writers[id] = it->second;
          else
            need_writer.push_back(id);
        }
      }
      for (const auto& id : need_writer) {
        auto w = std::make_shared<Writer<Envelope>>(participant_, topic::jobs(id), kStream);
        if (!scheduler_.has_worker(id)) continue;
        std::lock_guard lock(writers_mutex_);
        writers_[id] = std::move(w);
      }
      std::set<std::string> matched;
      for (const auto& [id, w] : writers)
        if (w->matched() > 0) matched.insert(id);

      Completions calls;
      // Idle, matched workers take queued jobs.
      const auto sends = scheduler_.assign(matched, calls);
      for (const auto& s : sends) {
        Envelope e;
        e.problem_id(s.problem);
        e.job_id(s.job);
        e.kind(to_string(s.kind));
        e.target(s.worker);
        e.sender(incarnation_);
        e.attempt(s.attempt);
        set_payload(e, s.payload);
        if (writers.at(s.worker)->write(e)) continue;
        spdlog::warn("master: sending job {} to {} failed; it goes back in the queue", s.job, s.worker);
        scheduler_.send_failed(s.job, s.worker);
      }
      for (auto& [call, outcome] : calls) call(std::move(outcome));
    }
  }

  Participant& participant_;
  std::string incarnation_;
  JobScheduler scheduler_;
  std::mutex writers_mutex_;
  std::map<std::string, std::shared_ptr<Writer<Envelope>>> writers_;  ///< per worker, made on the dispatcher's thread
  Writer<Envelope> cancel_;
  Reader<Envelope> results_;
  Reader<WorkerStatus> status_;
  std::thread thread_;
};

/// Waits for one job's outcome.
class JobWait : public std::enable_shared_from_this<JobWait> {
 public:
  /// The callback keeps this alive until it runs.
  JobCallback callback() {
    return [self = shared_from_this()](JobOutcome o) {
      std::lock_guard lock(self->mutex_);
      self->outcome_ = std::move(o);
      self->changed_.notify_all();
    };
  }
  std::optional<JobOutcome> get(const Deadline& deadline) {
    std::unique_lock lock(mutex_);
    while (!outcome_ && !deadline.expired()) changed_.wait_for(lock, std::chrono::milliseconds(20));
    return outcome_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<JobOutcome> outcome_;
};

/// The search's port onto the workers: skeletons from solver workers, groundings on
/// grounding workers (one in flight per live grounder).
class DdsBackend final : public SearchBackend {
 public:
  DdsBackend(Dispatcher& d, std::string problem, const Scene& scene, const proto::PredicateTable& table)
      : dispatcher_(d), problem_(std::move(problem)), scene_(scene), table_(table) {}
  ~DdsBackend() override {
    std::vector<std::string> open;
    {
      std::lock_guard lock(shared_->mutex);
      for (const auto& [ticket, job] : shared_->tickets) open.push_back(job);
    }
    for (const auto& job : open) dispatcher_.cancel(problem_, job);
  }

  SkeletonBatch skeletons(const std::vector<int>& targets, const std::vector<int>& excluded, const Deadline& deadline,
                          int limit) override {
    proto::SkeletonJob job;
    job.mutable_targets()->Add(targets.begin(), targets.end());
    job.mutable_excluded()->Add(excluded.begin(), excluded.end());
    job.set_budget_s(deadline.remaining());
    job.set_limit(limit);
    auto wait = std::make_shared<JobWait>();
    const std::string id = dispatcher_.add(JobKind::kSkeletons, problem_, job.SerializeAsString(), wait->callback());
    SkeletonBatch batch;
    batch.graph = std::make_shared<const Cmtg>(build_cmtg(scene_, table_, targets, excluded));
    batch.excluded = excluded;
    const auto outcome = wait->get(deadline);
    if (!outcome) {
      dispatcher_.cancel(problem_, id);
      return batch;
    }
    if (!outcome->ok) {
      if (deadline.expired()) return batch;
      throw std::runtime_error("skeleton job " + id + " " + outcome->error);
    }
    proto::SkeletonReply reply;
    if (!reply.ParseFromString(outcome->payload))
      throw std::runtime_error("skeleton job " + id + ": reply does not parse");
    for (const auto& s : reply.skeletons()) {
      Skeleton sk = skeleton_from_proto(s, *batch.graph);
      if (const std::string why = check_skeleton(*batch.graph, sk); !why.empty())
        throw std::runtime_error("skeleton job " + id + " returned an invalid skeleton: " + why);
      batch.skeletons.push_back(std::move(sk));
    }
    return batch;
  }

  int capacity() const override { return std::max(1, dispatcher_.live_workers(kGrounder)); }

  void start(int ticket, GroundingJob job, const Deadline& deadline) override {
    proto::GroundJob g;
    g.mutable_targets()->Add(job.targets.begin(), job.targets.end());
    g.mutable_excluded()->Add(job.excluded.begin(), job.excluded.end());
    *g.mutable_skeleton() = skeleton_to_proto(job.skeleton);
    *g.mutable_future() = to_plan(scene_, *job.future);
    g.set_seed(job.seed);
    g.set_budget_s(deadline.remaining());
    std::lock_guard lock(shared_->mutex);
    shared_->tickets[ticket] =
        dispatcher_.add(JobKind::kGround, problem_, g.SerializeAsString(), [shared = shared_, ticket](JobOutcome o) {
          std::lock_guard inner(shared->mutex);
          shared->tickets.erase(ticket);
          shared->done.emplace_back(ticket, std::move(o));
          shared->changed.notify_all();
        });
  }

  std::optional<GroundingDone> wait(const Deadline& deadline) override {
    std::unique_lock lock(shared_->mutex);
    while (shared_->done.empty()) {
      if (deadline.expired()) return std::nullopt;
      shared_->changed.wait_for(lock, std::chrono::milliseconds(20));
    }
    auto [ticket, outcome] = std::move(shared_->done.front());
    shared_->done.pop_front();
    lock.unlock();
    GroundingDone d;
    d.ticket = ticket;
    if (!outcome.ok) {
      if (deadline.expired() || outcome.cancelled) {
        d.error = outcome.error;
        return d;
      }
      throw std::runtime_error("grounding job " + outcome.error);
    }
    proto::GroundReply reply;
    if (!reply.ParseFromString(outcome.payload)) throw std::runtime_error("a grounding reply does not parse");
    d.result = grounding_from_proto(scene_, reply);
    return d;
  }
  const proto::PredicateTable* predicate_table() const override { return &table_; }

 private:
  Dispatcher& dispatcher_;
  std::string problem_;
  const Scene& scene_;
  const proto::PredicateTable& table_;
  /// Shared with the job callbacks, which may run after the backend is gone.
  struct Shared {
    std::mutex mutex;
    std::condition_variable changed;
    std::map<int, std::string> tickets;
    std::deque<std::pair<int, JobOutcome>> done;
  };
  std::shared_ptr<Shared> shared_ = std::make_shared<Shared>();
};

void fill_report(proto::SearchReport& r, const SearchResult& s, double elapsed, double predicate_s) {
  r.set_elapsed_s(elapsed);
  r.set_iterations(s.stats.iterations);
  r.set_skeletons(s.stats.skeletons_generated);
  r.set_groundings(s.stats.groundings);
  r.set_grounding_failures(s.stats.grounding_failures);
  r.set_grounding_partial(s.stats.grounding_partial);
  r.set_grounding_complete(s.stats.grounding_complete);
  r.set_found(s.found);
  r.set_time_steps(s.time_steps);
  r.set_moved_objects(s.moved_objects);
  r.set_seconds_to_first(s.seconds_to_first);
  r.set_seconds_to_best(s.seconds_to_best);
  r.set_predicate_seconds(predicate_s);
  r.set_mip_seconds(s.stats.mip_seconds);
  r.set_grounding_seconds(s.stats.grounding_seconds);
}

/// The report's state, and its text in the older `phase` field.
void set_report_state(proto::SearchReport& r, proto::RunState state) {
  r.set_state(state);
  r.set_phase(to_string(state));
}

bool is_finished(proto::RunState state) {
  return state == proto::RUN_STATE_DONE || state == proto::RUN_STATE_FAILED || state == proto::RUN_STATE_CANCELLED;
}

}  // namespace

namespace {

/// A fixed number of threads that serve problems in the order they came; the others wait
/// ("queued"). stop() drops what still waits and joins the threads.
class RunPool {
 public:
  explicit RunPool(int threads) {
    for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { loop(); });
  }
  ~RunPool() { stop(); }
  void post(std::function<void()> task) {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      queue_.push_back(std::move(task));
    }
    wake_.notify_one();
  }
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
      queue_.clear();
    }
    wake_.notify_all();
    for (auto& t : threads_)
      if (t.joinable()) t.join();
  }

 private:
  void loop() {
    for (;;) {
      std::function<void()> task;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
        if (stopping_) return;
        task = std::move(queue_.front());
        queue_.pop_front();
      }
      task();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> queue_;
  std::vector<std::thread> threads_;
  bool stopping_ = false;
};

}  // namespace

class Master::Impl {
 public:
  Impl(Participant& p, const MasterOptions& options)
      : options_(options),
        incarnation_("master-" + random_id()),
        store_(options.store),
        dispatcher_(p, incarnation_),
        replies_(p, topic::kReplies, kStream),
        problems_(p, topic::kProblems, kState),
        pool_(options.max_running),
        submit_(p, topic::kSubmit, kStream, [this](Envelope&& e) { on_submit(std::move(e)); }),
        control_(p, topic::kControl, kStream, [this](Envelope&& e) { on_control(std::move(e)); }) {
    prune();
    resume();
    keeper_ = std::thread([this] { keep(); });
  }

  ~Impl() {
    std::map<std::string, std::shared_ptr<Run>> runs;
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
      runs = runs_;
    }
    keeper_wake_.notify_all();
    if (keeper_.joinable()) keeper_.join();
    // Stopped runs are not finished: they stay unfinished in the store and resume on restart.
    for (auto& [id, run] : runs) run->cancel.cancel();
    pool_.stop();
  }

  const std::string& incarnation() const { return incarnation_; }
  const std::string& store_path() const { return store_.path(); }

 private:
  struct Run {
    std::string id, client, name;
    bool detached = false;
    CancelToken cancel;
    std::string cancel_reason = "cancelled by a client";
    Clock::time_point start = Clock::now();
    Clock::time_point lease_until = Clock::now();
    double submitted_at = JobStore::now();
    proto::RunState state = proto::RUN_STATE_QUEUED;
    proto::NoPlanReason no_plan_reason = proto::NO_PLAN_REASON_NONE;
    std::string message;
    int best_steps = 0;
    double finished_after = -1;
    std::optional<Envelope> final_reply;
  };

  /// A store call whose failure is logged, not thrown: the run goes on (a store that stops
  /// taking writes loses what it would have kept, and says so).
  template <class F>
  bool stored(const char* what, const std::string& id, F&& call) {
    try {
      call();
      return true;
    } catch (const std::exception& ex) {
      spdlog::error("master: cannot record the {} of problem {}: {}", what, id, ex.what());
      return false;
    }
  }

  void lease(Run& run) {
    run.lease_until =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.lease_s));
  }

  /// Starts the unfinished problems of the store again, from the start.
  void resume() {
    std::vector<StoredProblem> open;
    stored("unfinished problems", "*", [&] { open = store_.unfinished(); });
    if (open.empty()) return;
    spdlog::info("master: resuming {} unfinished problem(s) from the job store {}", open.size(), store_.path());
    std::lock_guard lock(mutex_);
    for (auto& p : open) {
      auto run = std::make_shared<Run>();
      run->id = p.id;
      run->client = p.client;
      run->name = p.name;
      run->detached = p.detached;
      run->submitted_at = p.submitted_at;
      lease(*run);  // its client has a lease's time to come back
      runs_[run->id] = run;
      post(run, p.kind, std::move(p.submission));
    }
  }

  void post(const std::shared_ptr<Run>& run, const std::string& kind, std::string bytes) {
    if (parse<SubmitKind>(kind) == SubmitKind::kNavigation)
      pool_.post([this, run, bytes = std::move(bytes)] { serve_navigation(*run, bytes); });
    else
      pool_.post([this, run, bytes = std::move(bytes)] { serve(*run, bytes); });
  }

  /// Deletes the finished problems older than the retention from the store and from memory.
  void prune() {
    const double before = JobStore::now() - options_.keep_finished_s;
    int n = 0;
    stored("retention", "*", [&] { n = store_.delete_finished_before(before); });
    if (n > 0)
      spdlog::info("master: deleted {} problem(s) finished more than {:.0f} s ago", n, options_.keep_finished_s);
    std::lock_guard lock(mutex_);
    std::erase_if(runs_, [&](const auto& kv) {
      const Run& r = *kv.second;
      return r.finished_after >= 0 && r.submitted_at + r.finished_after < before;
    });
  }

  /// Cancels the runs whose lease ran out; prunes the store once a minute.
  void keep() {
    auto last_prune = Clock::now();
    std::unique_lock lock(mutex_);
    while (!stopping_) {
      keeper_wake_.wait_for(lock, std::chrono::milliseconds(250));
      if (stopping_) break;
      std::vector<std::shared_ptr<Run>> expired;
      for (auto& [id, run] : runs_)
        if (!run->detached && run->finished_after < 0 && !run->cancel.cancelled() && Clock::now() > run->lease_until)
          expired.push_back(run);
      for (auto& run : expired) {
        run->cancel_reason = "cancelled: its client " + run->client + " renewed nothing for " +
                             std::to_string(static_cast<int>(options_.lease_s)) +
                             " s (submit with --detach to keep it)";
        spdlog::warn("master: problem {}: {}", run->id, run->cancel_reason);
      }
      lock.unlock();
      for (auto& run : expired) {
        run->cancel.cancel();
        dispatcher_.cancel(run->id);
      }
      if (since(last_prune) > 60) {
        prune();
        last_prune = Clock::now();
      }
      lock.lock();
    }
  }

  void reply(const std::string& problem, const std::string& client, ReplyKind kind, ReplyStatus status,
             const std::string& message, const std::string& bytes = "") {
    Envelope e;
    e.problem_id(problem);
    e.kind(to_string(kind));
    e.status(to_string(status));
    e.sender("master");
    e.target(client);
    e.message(message);
    set_payload(e, bytes);
    if (is_final(kind)) {  // kept to answer a re-sent submission, in memory and in the store
      int state = 0, reason = 0;
      std::string run_message;
      {
        std::lock_guard lock(mutex_);
        if (auto it = runs_.find(problem); it != runs_.end()) {
          it->second->final_reply = e;
          state = it->second->state;
          reason = it->second->no_plan_reason;
          run_message = it->second->message;
        }
      }
      stored("result", problem,
             [&] { store_.finish(problem, state, run_message, reason, e.kind(), e.status(), message, bytes); });
    }
    replies_.write(e);
  }

  /// The final reply of a finished problem (from memory, else from the store) addressed to
  /// `to`; nothing when the problem is not finished or not known.
  std::optional<Envelope> final_reply(const std::string& problem, const std::string& to) {
    std::optional<Envelope> e;
    {
      std::lock_guard lock(mutex_);
      if (auto it = runs_.find(problem); it != runs_.end()) {
        if (!it->second->final_reply) return std::nullopt;
        e = it->second->final_reply;
      }
    }
    if (!e) {
      std::optional<StoredProblem> p;
      stored("lookup", problem, [&] { p = store_.get(problem); });
      if (!p || !p->finished()) return std::nullopt;
      e.emplace();
      e->problem_id(problem);
      e->kind(p->final_kind);
      e->status(p->final_status);
      e->sender("master");
      e->message(p->final_message);
      set_payload(*e, p->final_payload);
    }
    e->target(to);
    return e;
  }

  /// Whether the store knows the problem (finished or not).
  bool in_store(const std::string& problem) {
    std::optional<StoredProblem> p;
    stored("lookup", problem, [&] { p = store_.get(problem); });
    return p.has_value();
  }

  void on_submit(Envelope&& e) {
    const auto kind = parse<SubmitKind>(e.kind());
    if (!kind) {
      spdlog::warn("master: submission {} from {} has the unknown kind '{}'; dropped", e.problem_id(), e.sender(),
                   e.kind());
      return;
    }
    if (e.problem_id().empty()) {
      spdlog::warn("master: submission from {} without a problem id; dropped", e.sender());
      return;
    }
    bool again = false;
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      if (auto it = runs_.find(e.problem_id()); it != runs_.end()) {
        again = true;
        if (it->second->client == e.sender()) lease(*it->second);
      }
    }
    if (!again) again = in_store(e.problem_id());  // finished, and no longer in memory
    if (again) {
      // A re-sent submission (its client has heard nothing yet, or lost its master) counts
      // once; the replies it may have missed are sent again.
      reply(e.problem_id(), e.sender(), ReplyKind::kAccepted, ReplyStatus::kOk, "");
      if (auto f = final_reply(e.problem_id(), e.sender())) replies_.write(*f);
      return;
    }
    auto run = std::make_shared<Run>();
    run->id = e.problem_id();
    run->client = e.sender();
    run->detached = e.message() == "detached";
    lease(*run);
    StoredProblem p;
    p.id = run->id;
    p.client = run->client;
    p.kind = e.kind();
    p.submission = payload(e);
    p.detached = run->detached;
    p.state = proto::RUN_STATE_QUEUED;
    p.submitted_at = run->submitted_at;
    try {
      store_.put(p);
    } catch (const std::exception& ex) {
      spdlog::error("master: cannot record problem {}: {}", run->id, ex.what());
      reply(run->id, run->client, ReplyKind::kError, ReplyStatus::kFailed,
            std::string("the master cannot record the problem: ") + ex.what());
      return;
    }
    std::lock_guard lock(mutex_);
    if (stopping_ || runs_.count(run->id)) return;
    runs_[run->id] = run;
    // Keep the last finished runs in memory; the store keeps them all (until the retention).
    std::vector<std::string> finished;
    for (const auto& [id, r] : runs_)
      if (r->finished_after >= 0) finished.push_back(id);
    if (finished.size() > 100) {
      std::sort(finished.begin(), finished.end(),
                [&](const auto& a, const auto& b) { return runs_[a]->start < runs_[b]->start; });
      for (std::size_t i = 0; i + 100 < finished.size(); ++i) runs_.erase(finished[i]);
    }
    post(run, p.kind, std::move(p.submission));
  }

  void fill_status(proto::ProblemStatus& s, const Run& r) {
    s.set_problem_id(r.id);
    s.set_name(r.name);
    s.set_client(r.client);
    s.set_run_state(r.state);
    s.set_state(to_string(r.state));
    s.set_no_plan_reason(r.no_plan_reason);
    s.set_elapsed_s(r.finished_after >= 0 ? r.finished_after : since(r.start));
    s.set_best_time_steps(r.best_steps);
    s.set_message(r.message);
    s.set_age_s(JobStore::now() - r.submitted_at);
    s.set_detached(r.detached);
  }

  static void fill_status(proto::ProblemStatus& s, const StoredProblem& p) {
    s.set_problem_id(p.id);
    s.set_name(p.name);
    s.set_client(p.client);
    const auto state =
        proto::RunState_IsValid(p.state) ? static_cast<proto::RunState>(p.state) : proto::RUN_STATE_UNSPECIFIED;
    s.set_run_state(state);
    s.set_state(to_string(state));
    s.set_no_plan_reason(proto::NoPlanReason_IsValid(p.no_plan_reason)
                             ? static_cast<proto::NoPlanReason>(p.no_plan_reason)
                             : proto::NO_PLAN_REASON_NONE);
    s.set_elapsed_s((p.finished() ? p.finished_at : JobStore::now()) - p.submitted_at);
    s.set_best_time_steps(p.best_steps);
    s.set_message(p.message);
    s.set_age_s(JobStore::now() - p.submitted_at);
    s.set_detached(p.detached);
  }

  /// The status of every stored problem (or one), live runs from memory.
  proto::StatusReply status_of(const std::string& only) {
    std::vector<StoredProblem> rows;
    const bool from_store = stored("list", "*", [&] { rows = store_.list(); });
    proto::StatusReply status;
    std::lock_guard lock(mutex_);
    std::set<std::string> listed;
    for (const auto& p : rows) {
      if (!only.empty() && p.id != only) continue;
      auto* s = status.add_problems();
      if (auto it = runs_.find(p.id); it != runs_.end())
        fill_status(*s, *it->second);
      else
        fill_status(*s, p);
      listed.insert(p.id);
    }
    if (!from_store)
      for (const auto& [id, r] : runs_)
        if ((only.empty() || id == only) && !listed.count(id)) fill_status(*status.add_problems(), *r);
    return status;
  }

  void on_control(Envelope&& e) {
    const auto kind = parse<ControlKind>(e.kind());
    if (!kind) {
      spdlog::warn("master: control request from {} has the unknown kind '{}'; dropped", e.sender(), e.kind());
      return;
    }
    std::shared_ptr<Run> run;
    {
      std::lock_guard lock(mutex_);
      if (auto it = runs_.find(e.problem_id()); it != runs_.end()) run = it->second;
    }
    switch (*kind) {
      case ControlKind::kCancel: {
        if (!run) {
          if (in_store(e.problem_id()))
            reply(e.problem_id(), e.sender(), ReplyKind::kCancelAck, ReplyStatus::kOk, "it had already finished");
          else
            reply(e.problem_id(), e.sender(), ReplyKind::kCancelAck, ReplyStatus::kUnknownProblem,
                  "no problem with id '" + e.problem_id() + "'");
          return;
        }
        run->cancel.cancel();
        dispatcher_.cancel(run->id);
        reply(run->id, e.sender(), ReplyKind::kCancelAck, ReplyStatus::kOk, "cancelling; state was " + state_of(*run));
        return;
      }
      case ControlKind::kStatus:
        reply(e.problem_id(), e.sender(), ReplyKind::kStatus, ReplyStatus::kOk, "",
              status_of(e.problem_id()).SerializeAsString());
        return;
      case ControlKind::kRenew: {
        if (run) {
          std::lock_guard lock(mutex_);
          if (run->client == e.sender()) lease(*run);
        }
        const bool known = run || in_store(e.problem_id());
        reply(e.problem_id(), e.sender(), ReplyKind::kRenewAck, known ? ReplyStatus::kOk : ReplyStatus::kUnknownProblem,
              known ? "" : "no problem with id '" + e.problem_id() + "'");
        // A client still renewing has not had its final reply: it may have been written
        // before this master's writer matched the client's reader.
        if (auto f = final_reply(e.problem_id(), e.sender())) replies_.write(*f);
        return;
      }
      case ControlKind::kResult: {
        std::optional<StoredProblem> p;
        stored("lookup", e.problem_id(), [&] { p = store_.get(e.problem_id()); });
        if (!p) {
          reply(e.problem_id(), e.sender(), ReplyKind::kResult, ReplyStatus::kUnknownProblem,
                "no problem with id '" + e.problem_id() + "'");
          return;
        }
        proto::StoredResult r;
        {
          std::lock_guard lock(mutex_);
          if (run)
            fill_status(*r.mutable_status(), *run);
          else
            fill_status(*r.mutable_status(), *p);
        }
        r.set_finished(p->finished());
        r.set_submit_kind(p->kind);
        r.set_submission(p->submission);
        if (p->finished()) {
          r.set_final_kind(p->final_kind);
          r.set_final_status(p->final_status);
          r.set_final_message(p->final_message);
          r.set_final_payload(p->final_payload);
        } else if (!p->best.empty()) {
          r.set_final_payload(p->best);  // the best plan so far, not final
        }
        reply(e.problem_id(), e.sender(), ReplyKind::kResult, ReplyStatus::kOk, "", r.SerializeAsString());
        return;
      }
    }
  }

  std::string state_of(const Run& run) {
    std::lock_guard lock(mutex_);
    return to_string(run.state);
  }

  void set_name(Run& run, const std::string& name) {
    {
      std::lock_guard lock(mutex_);
      run.name = name;
    }
    stored("name", run.id, [&] { store_.set_name(run.id, name); });
  }

  void set_state(Run& run, proto::RunState state, const std::string& message = "",
                 proto::NoPlanReason reason = proto::NO_PLAN_REASON_NONE) {
    {
      std::lock_guard lock(mutex_);
      run.state = state;
      run.message = message;
      run.no_plan_reason = reason;
      if (is_finished(state)) run.finished_after = since(run.start);
    }
    stored("state", run.id, [&] { store_.update_state(run.id, state, message, reason); });
  }
  void publish_bundle(const std::string& id, const proto::Problem& problem, const proto::PredicateTable* table) {
    proto::ProblemBundle bundle;
    *bundle.mutable_problem() = problem;
    if (table) {
      *bundle.mutable_predicates() = *table;
      bundle.set_predicates_known(true);
    }
    Envelope e;
    e.problem_id(id);
    e.kind(to_string(BroadcastKind::kProblem));
    set_payload(e, bundle.SerializeAsString());
    problems_.write(e);
  }

  void serve(Run& run, const std::string& bytes) {
    reply(run.id, run.client, ReplyKind::kAccepted, ReplyStatus::kOk, "");
    proto::SubmitRequest request;
    if (!request.ParseFromString(bytes)) {
      set_state(run, proto::RUN_STATE_FAILED, "the submission does not parse");
      reply(run.id, run.client, ReplyKind::kError, ReplyStatus::kBadInput,
            "the submission does not parse as a SubmitRequest");
      return;
    }
    set_name(run, request.problem().name());
    std::unique_ptr<Scene> scene;
    try {
      check_submission_numbers(request, "submission of problem '" + run.name + "'");
      scene = std::make_unique<Scene>(Scene::from_received(request.problem(), "problem '" + run.name + "'"));
    } catch (const std::exception& ex) {
      set_state(run, proto::RUN_STATE_FAILED, ex.what());
      reply(run.id, run.client, ReplyKind::kError, ReplyStatus::kBadInput, ex.what());
      return;
    }
    const double budget = request.budget_s() > 0 ? request.budget_s() : scene->settings().time_budget_s;
    const Deadline deadline = Deadline::in(budget, run.cancel);
    // However the run ends, its bundle leaves the problems topic's (transient-local) history.
    struct Unpublish {
      Writer<Envelope>& problems;
      std::string id;
      ~Unpublish() {
        Envelope key;
        key.problem_id(id);
        problems.unregister(key);
      }
    } unpublish{problems_, run.id};
    try {
      publish_bundle(run.id, request.problem(), nullptr);
      set_state(run, proto::RUN_STATE_PREDICATES);
      // One predicate job per robot, spread over the predicate workers.
      const std::size_t n = scene->robots().size();
      std::vector<std::shared_ptr<JobWait>> waits;
      for (std::size_t r = 0; r < n; ++r) {
        proto::PredicateJob job;
        job.set_robot(scene->robots()[r].name);
        job.set_budget_s(deadline.remaining());
        waits.push_back(std::make_shared<JobWait>());
        dispatcher_.add(JobKind::kPredicates, run.id, job.SerializeAsString(), waits.back()->callback());
      }
      std::vector<proto::PredicateTable> tables(n);
      for (std::size_t r = 0; r < n; ++r) {
        const auto outcome = waits[r]->get(deadline);
        if (run.cancel.cancelled()) return finish_cancelled(run);
        if (!outcome) throw std::runtime_error("the time budget ran out while computing predicates");
        if (!outcome->ok)
          throw std::runtime_error("predicates of robot " + scene->robots()[r].name + ": " + outcome->error);
        if (!tables[r].ParseFromString(outcome->payload)) throw std::runtime_error("a predicate table does not parse");
      }
      const proto::PredicateTable table = merge_predicates(*scene, tables);
      const double predicate_s = since(run.start);
      publish_bundle(run.id, request.problem(), &table);
      set_state(run, proto::RUN_STATE_SEARCH);
      reply(run.id, run.client, ReplyKind::kProgress, ReplyStatus::kPredicates, "predicates computed");

      SearchResult result;
      {
        DdsBackend backend(dispatcher_, run.id, *scene, table);
        SearchOptions options;
        options.deadline = deadline;
        options.stop_at_first = request.first();
        options.started = run.start;  // the reported plan times count the predicates too
        auto last = Clock::now() - std::chrono::seconds(1);
        options.progress = [&](const SearchResult& r, bool improved) {
          if (!improved && since(last) < 0.5) return;
          last = Clock::now();
          proto::SearchReport report;
          fill_report(report, r, since(run.start), predicate_s);
          set_report_state(report, proto::RUN_STATE_SEARCH);
          if (improved) {
            {
              std::lock_guard lock(mutex_);
              run.best_steps = r.time_steps;
            }
            if (r.found) {  // the best plan so far goes to the store, not on the wire
              proto::SearchReport best = report;
              *best.mutable_plan() = r.plan;
              stored("best plan", run.id, [&] { store_.put_best(run.id, best.SerializeAsString(), r.time_steps); });
            }
          }
          reply(run.id, run.client, ReplyKind::kProgress, improved ? ReplyStatus::kImproved : ReplyStatus::kSearching,
                "", report.SerializeAsString());
        };
        result = search_plan(*scene, backend, options);
      }
      if (run.cancel.cancelled()) return finish_cancelled(run);
      proto::SearchReport report;
      fill_report(report, result, since(run.start), predicate_s);
      set_report_state(report, proto::RUN_STATE_DONE);
      if (result.found) {
        *report.mutable_plan() = result.plan;
        set_state(run, proto::RUN_STATE_DONE);
        reply(run.id, run.client, ReplyKind::kPlan, ReplyStatus::kOk, "", report.SerializeAsString());
      } else {
        report.set_no_plan_reason(result.no_plan_reason);
        set_state(run, proto::RUN_STATE_DONE, result.message, result.no_plan_reason);
        reply(run.id, run.client, ReplyKind::kNoPlan, ReplyStatus::kNoPlan, result.message, report.SerializeAsString());
      }
    } catch (const std::exception& ex) {
      if (run.cancel.cancelled()) return finish_cancelled(run);
      spdlog::error("master: problem {} failed: {}", run.id, ex.what());
      set_state(run, proto::RUN_STATE_FAILED, ex.what());
      dispatcher_.cancel(run.id);
      reply(run.id, run.client, ReplyKind::kError, ReplyStatus::kFailed, ex.what());
    }
  }

  /// A CBTAMP problem: checked here, planned by one solver worker.
  void serve_navigation(Run& run, const std::string& bytes) {
    reply(run.id, run.client, ReplyKind::kAccepted, ReplyStatus::kOk, "");
    proto::NavigationJob job;
    if (!job.ParseFromString(bytes)) {
      set_state(run, proto::RUN_STATE_FAILED, "the submission does not parse");
      reply(run.id, run.client, ReplyKind::kError, ReplyStatus::kBadInput,
            "the submission does not parse as a NavigationJob");
      return;
    }
    set_name(run, job.problem().name());
    try {
      check_submission_numbers(job, "submission of navigation problem '" + run.name + "'");
      nav::check_problem(job.problem(), "problem '" + run.name + "'");
    } catch (const std::exception& ex) {
      set_state(run, proto::RUN_STATE_FAILED, ex.what());
      reply(run.id, run.client, ReplyKind::kError, ReplyStatus::kBadInput, ex.what());
      return;
    }
    const double budget = job.budget_s() > 0 ? job.budget_s() : 60.0;
    job.set_budget_s(budget);
    const Deadline deadline = Deadline::in(budget + 10, run.cancel);
    set_state(run, proto::RUN_STATE_SEARCH);
    auto wait = std::make_shared<JobWait>();
    dispatcher_.add(JobKind::kNavigate, run.id, job.SerializeAsString(), wait->callback());
    const auto outcome = wait->get(deadline);
    if (run.cancel.cancelled()) return finish_cancelled(run);
    if (!outcome || !outcome->ok) {
      const std::string why = outcome ? outcome->error : "the time budget ran out";
      set_state(run, proto::RUN_STATE_FAILED, why);
      dispatcher_.cancel(run.id);
      reply(run.id, run.client, ReplyKind::kError, ReplyStatus::kFailed, why);
      return;
    }
    proto::NavigationJobReply r;
    r.ParseFromString(outcome->payload);
    if (r.found()) {
      set_state(run, proto::RUN_STATE_DONE);
      {
        std::lock_guard lock(mutex_);
        run.best_steps = r.plan().actions_size();
      }
      reply(run.id, run.client, ReplyKind::kPlan, ReplyStatus::kNavigation, "", outcome->payload);
    } else {
      set_state(run, proto::RUN_STATE_DONE, r.message(), r.reason());
      reply(run.id, run.client, ReplyKind::kNoPlan, ReplyStatus::kNavigation, r.message(), outcome->payload);
    }
  }

  void finish_cancelled(Run& run) {
    dispatcher_.cancel(run.id);
    std::string reason;
    {
      std::lock_guard lock(mutex_);
      // The master is stopping: the run stays unfinished in the store and resumes on restart.
      if (stopping_) return;
      reason = run.cancel_reason;
    }
    set_state(run, proto::RUN_STATE_CANCELLED, reason);
    reply(run.id, run.client, ReplyKind::kCancelled, ReplyStatus::kCancelled, reason);
  }

  MasterOptions options_;
  std::string incarnation_;
  JobStore store_;
  Dispatcher dispatcher_;
  Writer<Envelope> replies_, problems_;
  std::mutex mutex_;
  std::condition_variable keeper_wake_;
  std::map<std::string, std::shared_ptr<Run>> runs_;
  bool stopping_ = false;
  RunPool pool_;
  Reader<Envelope> submit_, control_;
  std::thread keeper_;
};

namespace {
MasterOptions with_max_running(int max_running) {
  MasterOptions o;
  o.max_running = max_running;
  return o;
}
}  // namespace

Master::Master(Participant& participant, int max_running) : Master(participant, with_max_running(max_running)) {}

Master::Master(Participant& participant, const MasterOptions& options)
    : impl_(std::make_unique<Impl>(participant, options)) {
  spdlog::info("master {} up on domain {} cluster {}, serving {} problems at a time; job store {}",
               impl_->incarnation(), participant.config().domain, participant.config().cluster, options.max_running,
               impl_->store_path());
}

Master::~Master() = default;

}  // namespace gtamp::service
