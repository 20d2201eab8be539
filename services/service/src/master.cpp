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
#include "gtamp/service/protocol.hpp"

namespace gtamp::service {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The DDS side of job dispatch: worker status and results in, jobs and cancels out, one
/// writer per worker; the scheduling itself is the JobScheduler's.
class Dispatcher {
 public:
  explicit Dispatcher(Participant& p)
      : participant_(p),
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
    while (scheduler_.wait(std::chrono::milliseconds(50))) {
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
  Impl(Participant& p, int max_running)
      : dispatcher_(p),
        replies_(p, topic::kReplies, kStream),
        problems_(p, topic::kProblems, kState),
        pool_(max_running),
        submit_(p, topic::kSubmit, kStream, [this](Envelope&& e) { on_submit(std::move(e)); }),
        control_(p, topic::kControl, kStream, [this](Envelope&& e) { on_control(std::move(e)); }) {}

  ~Impl() {
    std::map<std::string, std::shared_ptr<Run>> runs;
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
      runs = runs_;
    }
    for (auto& [id, run] : runs) run->cancel.cancel();
    pool_.stop();
  }

 private:
  struct Run {
    std::string id, client, name;
    CancelToken cancel;
    Clock::time_point start = Clock::now();
    proto::RunState state = proto::RUN_STATE_QUEUED;
    proto::NoPlanReason no_plan_reason = proto::NO_PLAN_REASON_NONE;
    std::string message;
    int best_steps = 0;
    double finished_after = -1;
    std::optional<Envelope> final_reply;
  };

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
    if (is_final(kind)) {  // kept to answer a re-sent submission
      std::lock_guard lock(mutex_);
      if (auto it = runs_.find(problem); it != runs_.end()) it->second->final_reply = e;
    }
    replies_.write(e);
  }

  void on_submit(Envelope&& e) {
    const auto kind = parse<SubmitKind>(e.kind());
    if (!kind) {
      spdlog::warn("master: submission {} from {} has the unknown kind '{}'; dropped", e.problem_id(), e.sender(),
                   e.kind());
      return;
    }
    bool again = false;
    std::optional<Envelope> final_reply;
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      if (auto it = runs_.find(e.problem_id()); it != runs_.end()) again = true, final_reply = it->second->final_reply;
    }
    if (again) {
      // A re-sent submission (its client has heard nothing yet) counts once; the replies it
      // may have missed (sent before the replies writer matched its reader) are sent again.
      reply(e.problem_id(), e.sender(), ReplyKind::kAccepted, ReplyStatus::kOk, "");
      if (final_reply) replies_.write(*final_reply);
      return;
    }
    {
      std::lock_guard lock(mutex_);
      if (stopping_ || runs_.count(e.problem_id())) return;
      auto run = std::make_shared<Run>();
      run->id = e.problem_id();
      run->client = e.sender();
      runs_[run->id] = run;
      // Keep the last finished runs for `status`.
      std::vector<std::string> finished;
      for (const auto& [id, r] : runs_)
        if (r->finished_after >= 0) finished.push_back(id);
      if (finished.size() > 100) {
        std::sort(finished.begin(), finished.end(),
                  [&](const auto& a, const auto& b) { return runs_[a]->start < runs_[b]->start; });
        for (std::size_t i = 0; i + 100 < finished.size(); ++i) runs_.erase(finished[i]);
      }
      if (*kind == SubmitKind::kNavigation)
        pool_.post([this, run, bytes = payload(e)] { serve_navigation(*run, bytes); });
      else
        pool_.post([this, run, bytes = payload(e)] { serve(*run, bytes); });
    }
  }

  void on_control(Envelope&& e) {
    const auto kind = parse<ControlKind>(e.kind());
    if (!kind) {
      spdlog::warn("master: control request from {} has the unknown kind '{}'; dropped", e.sender(), e.kind());
      return;
    }
    if (*kind == ControlKind::kCancel) {
      std::shared_ptr<Run> run;
      {
        std::lock_guard lock(mutex_);
        auto it = runs_.find(e.problem_id());
        if (it != runs_.end()) run = it->second;
      }
      if (!run) {
        reply(e.problem_id(), e.sender(), ReplyKind::kCancelAck, ReplyStatus::kUnknownProblem,
              "no problem with id '" + e.problem_id() + "'");
        return;
      }
      run->cancel.cancel();
      dispatcher_.cancel(run->id);
      reply(run->id, e.sender(), ReplyKind::kCancelAck, ReplyStatus::kOk, "cancelling; state was " + state_of(*run));
      return;
    }
    if (*kind == ControlKind::kStatus) {
      proto::StatusReply status;
      {
        std::lock_guard lock(mutex_);
        for (const auto& [id, r] : runs_) {
          if (!e.problem_id().empty() && id != e.problem_id()) continue;
          auto* s = status.add_problems();
          s->set_problem_id(id);
          s->set_name(r->name);
          s->set_client(r->client);
          s->set_run_state(r->state);
          s->set_state(to_string(r->state));
          s->set_no_plan_reason(r->no_plan_reason);
          s->set_elapsed_s(r->finished_after >= 0 ? r->finished_after : since(r->start));
          s->set_best_time_steps(r->best_steps);
          s->set_message(r->message);
        }
      }
      reply(e.problem_id(), e.sender(), ReplyKind::kStatus, ReplyStatus::kOk, "", status.SerializeAsString());
    }
  }

  std::string state_of(const Run& run) {
    std::lock_guard lock(mutex_);
    return to_string(run.state);
  }

  void set_name(Run& run, const std::string& name) {
    std::lock_guard lock(mutex_);
    run.name = name;
  }

  void set_state(Run& run, proto::RunState state, const std::string& message = "",
                 proto::NoPlanReason reason = proto::NO_PLAN_REASON_NONE) {
    std::lock_guard lock(mutex_);
    run.state = state;
    run.message = message;
    run.no_plan_reason = reason;
    if (is_finished(state)) run.finished_after = since(run.start);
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
          if (improved) {
            std::lock_guard lock(mutex_);
            run.best_steps = r.time_steps;
          }
          proto::SearchReport report;
          fill_report(report, r, since(run.start), predicate_s);
          set_report_state(report, proto::RUN_STATE_SEARCH);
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
    set_state(run, proto::RUN_STATE_CANCELLED);
    reply(run.id, run.client, ReplyKind::kCancelled, ReplyStatus::kCancelled, "cancelled by a client");
  }

  Dispatcher dispatcher_;
  Writer<Envelope> replies_, problems_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Run>> runs_;
  bool stopping_ = false;
  RunPool pool_;
  Reader<Envelope> submit_, control_;
};

Master::Master(Participant& participant, int max_running) : impl_(std::make_unique<Impl>(participant, max_running)) {
  spdlog::info("master up on domain {} cluster {}, serving {} problems at a time", participant.config().domain,
               participant.config().cluster, max_running);
}

Master::~Master() = default;

}  // namespace gtamp::service
