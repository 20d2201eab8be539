#include "gtamp/master/mcts.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

#include "gtamp/core/error.hpp"
#include "gtamp/master/backend.hpp"
#include "gtamp/solver/cmtg.hpp"
#include "gtamp/solver/diagnosis.hpp"
#include "gtamp/validator/validator.hpp"

namespace gtamp {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Edge {
  std::shared_ptr<const Cmtg> graph;
  std::vector<int> excluded;  ///< objects moved by the tail's sequence (the graph omits them)
  Skeleton skeleton;
  double prior = 1.0;
  double value = 0.0;
  int visits = 0;
  int child = -1;        ///< head node once evaluated
  bool closed = false;   ///< nothing more to gain below this edge
  bool pending = false;  ///< being grounded now
  int slices = 0;        ///< groundings of it stopped at the end of their slice so far
};

/// An edge being grounded, with the path that led to it (for backpropagation).
struct InFlight {
  std::vector<int> path_nodes, path_edges;
};

struct Node {
  std::shared_ptr<const GroundedSequence> sequence;
  std::vector<int> edges;
  int visits = 0;
  bool terminal = false;
  bool expanding = false;  ///< its skeleton MIP is running (asynchronous expansion)
  bool extending = false;  ///< its first skeletons came apart; the rest of its batch is coming
  /// Its first skeleton came alone and the rest of its batch is asked for when the search
  /// comes back to it (one grounding at a time): what its skeletons move.
  std::optional<std::vector<int>> rest_of_batch = std::nullopt;
};

/// A node whose skeletons are being computed while the search goes on with other edges;
/// the edge that led to it gets its reward (backpropagated along `path`) when they come.
/// With `edge` < 0 it is an extension: the rest of a batch whose first skeletons are in.
struct Expansion {
  int node = -1, edge = -1;
  InFlight path;
  Clock::time_point started;
  std::vector<int> objects;  ///< what the node's skeletons move
  bool first_only = false;   ///< asked for its first skeletons; the rest follows as an extension
  std::future<SkeletonBatch> batch;
};

int moved_count(const GroundedSequence& s) { return static_cast<int>(objects_moved(s).size()); }

class Search {
 public:
  /// `round` > 0 grounds with other seeds (a restart); `start` is when planning began; the
  /// counts start from `before`, those of the rounds run so far, so that they only grow.
  Search(const Scene& scene, SearchBackend& backend, const SearchOptions& options, int round, Clock::time_point start,
         const SearchStats& before = {})
      : scene_(scene),
        backend_(backend),
        options_(options),
        start_(start),
        round_(round),
        job_deadline_(options.deadline.also_cancelled_by(stop_jobs_)),
        slice_s_(options.grounding_slice_s > 0 ? options.grounding_slice_s
                                               : std::max(2.0, options.deadline.remaining() / 8)) {
    result_.stats = before;
    result_.restarts = round;
  }
  // Pending expansions end (their futures join) once their deadline is cancelled.
  ~Search() { stop_jobs_.cancel(); }

  SearchResult run() {
    nodes_.push_back({std::make_shared<GroundedSequence>(), {}, 0, false});
    // Goal objects already in their goal region are no targets (they move only as blockers).
    const std::vector<int> goals = open_goal_objects(scene_);
    if (goals.empty()) {
      // Nothing to move: the empty plan, which the validator checks like any other.
      accept(*nodes_[0].sequence);
      if (!result_.found)
        result_.message = "the goal is met at the start, but the empty plan fails validation: " + last_rejection_;
      result_.exhausted = !result_.found;
      return finish();
    }
    // A goal object that the predicates leave no way to move has no skeleton: say why at once.
    if (const proto::PredicateTable* table = backend_.predicate_table()) {
      GoalDiagnosis why = diagnose_goals(scene_, *table, goals);
      if (why.reason != proto::NO_PLAN_REASON_NONE) {
        result_.exhausted = true;
        result_.no_plan_reason = why.reason;
        result_.message = std::move(why.message);
        return result_;  // nothing was tried: the cause is the whole message
      }
    }
    expand(0, goals);
    if (nodes_[0].edges.empty()) {
      // An empty root is proof of no plan only when the MIP was not cut short.
      result_.exhausted = !options_.deadline.expired();
      result_.no_plan_reason =
          result_.exhausted ? proto::NO_PLAN_NO_SKELETON : no_plan_reason(false, options_.deadline);
      result_.message = result_.exhausted
                            ? "no task skeleton of at most " + std::to_string(scene_.settings().max_time_steps) +
                                  " time steps (max_time_steps) moves the goal objects"
                            : "the time budget ran out before the skeleton MIP found a first skeleton";
      return finish();
    }
    while (!options_.deadline.expired()) {
      collect_expansions(false);
      // Fill the backend with edges, then take one result.
      bool spent = false;
      while (static_cast<int>(in_flight_.size()) < backend_.capacity() && !awaiting_new_node()) {
        const Pick pick = dispatch();
        if (pick == Pick::kBusy) break;
        if (pick == Pick::kSpent) {
          spent = true;
          break;
        }
      }
      if (spent && in_flight_.empty() && expansions_.empty()) {
        result_.exhausted = true;
        break;
      }
      if (in_flight_.empty()) {
        collect_expansions(true);
        continue;
      }
      // With expansions pending, groundings are waited for in short slices.
      std::optional<GroundingDone> done = backend_.wait(
          expansions_.empty() ? options_.deadline : Deadline::in(std::min(0.005, options_.deadline.remaining())));
      if (!done) continue;
      complete(std::move(*done));
      ++result_.stats.iterations;
      if (options_.progress) options_.progress(result_, false);
      if (result_.found && (options_.stop_at_first || best_is_optimal())) break;
    }
    stop_jobs_.cancel();
    return finish();
  }

 private:
  /// New edges under `node` for moving `objects` in front of the node's sequence.
  /// Returns the minimal skeleton's (time steps, moved objects), or (0, 0) for none.
  std::pair<int, int> expand(int node, const std::vector<int>& objects) {
    const auto t0 = Clock::now();
    const GroundedSequence& s = *nodes_[node].sequence;
    const int first = first_skeletons();
    const bool first_only = first > 0;
    const SkeletonBatch batch = backend_.skeletons(objects, objects_moved(s), options_.deadline, first);
    result_.stats.mip_seconds += since(t0);
    const auto best = attach(node, batch);
    if (first_only && !batch.skeletons.empty()) {
      if (backend_.capacity() > 1)
        start_expansion(node, -1, {}, objects, false);
      else
        nodes_[node].rest_of_batch = objects;
    }
    return best;
  }

  /// A node's first skeletons are asked for apart from the rest of its batch, as many as
  /// groundings run at once: one MIP solve each (e.g. 0.03 s instead of 0.12 s for a batch
  /// of 5 on PA10, 0.3 s instead of 1.1 s on box moving), and they are the edges the
  /// selection takes first anyway. With groundings to spare, the solver finds the rest of the
  /// batch while the workers ground them (asking for one alone left the second worker idle
  /// for the rest's first solve, 0.4 s at the root of 6-arm packaging); with one grounding at
  /// a time, the rest is solved when the search comes back to the node (`complete_batch`), so
  /// that search stays sequential and deterministic, and a first skeleton that grounds saves
  /// the rest. 0: the whole batch at once (it is no larger).
  int first_skeletons() const {
    const int batch = scene_.settings().max_skeletons, at_once = std::max(1, backend_.capacity());
    return batch > at_once ? at_once : 0;
  }

  /// Solves the rest of `node`'s batch when the search comes back to the node: it was
  /// visited before, or its first skeleton is spent.
  void complete_batch(int node) {
    Node& d = nodes_[node];
    if (!d.rest_of_batch) return;
    if (d.visits == 0 && std::any_of(d.edges.begin(), d.edges.end(), [&](int e) { return !edges_[e].closed; })) return;
    const std::vector<int> objects = std::move(*d.rest_of_batch);
    d.rest_of_batch.reset();
    const auto t0 = Clock::now();
    const SkeletonBatch batch = backend_.skeletons(objects, objects_moved(*d.sequence), options_.deadline, 0);
    result_.stats.mip_seconds += since(t0);
    attach(node, batch);
  }

  /// Starts the expansion of a partially grounded `node` on another thread.
  void expand_async(int node, int edge, InFlight path, const std::vector<int>& objects) {
    nodes_[node].expanding = true;
    start_expansion(node, edge, std::move(path), objects, first_skeletons() > 0);
  }

  /// Asks for `node`'s skeletons on another thread: its first ones (`first_only`), its whole
  /// batch, or (`edge` < 0) the rest of a batch whose first skeletons are attached.
  void start_expansion(int node, int edge, InFlight path, const std::vector<int>& objects, bool first_only) {
    if (edge < 0) nodes_[node].extending = true;
    Expansion x{node, edge, std::move(path), Clock::now(), objects, first_only, {}};
    x.batch = std::async(std::launch::async, [this, objects, limit = first_only ? first_skeletons() : 0,
                                              excluded = objects_moved(*nodes_[node].sequence)] {
      return backend_.skeletons(objects, excluded, job_deadline_, limit);
    });
    expansions_.push_back(std::move(x));
  }

  /// True while the skeletons of a node that a grounding just reached are being solved, for
  /// at most a fifth of the mean grounding time so far. Alone, the search would expand that
  /// node first and often take one of its edges next; a free worker that did not wait would
  /// ground a sibling instead, mostly the same first steps again (roof bolting 3: five
  /// groundings of the bolt's step before the blockers' skeleton, 2 workers slower than 1).
  bool awaiting_new_node() const {
    const int done = result_.stats.groundings;
    const double hold = done > 0 ? 0.2 * result_.stats.grounding_seconds / done : 0.0;
    return std::any_of(expansions_.begin(), expansions_.end(),
                       [&](const Expansion& x) { return x.edge >= 0 && since(x.started) < hold; });
  }

  /// Takes in the finished expansions (with `block`, waits a little for one).
  void collect_expansions(bool block) {
    for (auto it = expansions_.begin(); it != expansions_.end();) {
      const auto wait =
          block && it == expansions_.begin() ? std::chrono::milliseconds(5) : std::chrono::milliseconds(0);
      if (it->batch.wait_for(wait) != std::future_status::ready) {
        ++it;
        continue;
      }
      Expansion x = std::move(*it);
      it = expansions_.erase(it);
      const SkeletonBatch batch = x.batch.get();  // rethrows a transport failure
      result_.stats.mip_seconds += since(x.started);
      const auto [steps, moved] = attach(x.node, batch);
      if (x.edge < 0) {  // the rest of a batch: more edges, no reward
        nodes_[x.node].extending = false;
        continue;
      }
      nodes_[x.node].expanding = false;
      const double reward = partial_reward(x.node, x.edge, steps, moved, x.objects);
      for (int e : x.path.path_edges) edges_[e].value += reward;
      if (x.first_only && !batch.skeletons.empty()) start_expansion(x.node, -1, {}, x.objects, false);
    }
  }

  /// Adds the edges of `batch` under `node` (but for skeletons it already has); returns the
  /// minimal skeleton's (time steps, moved objects), or (0, 0) for none.
  std::pair<int, int> attach(int node, const SkeletonBatch& batch) {
    const auto& graph = batch.graph;
    const auto& skeletons = batch.skeletons;
    std::pair<int, int> best{0, 0};
    for (const auto& sk : skeletons) {
      if (std::any_of(nodes_[node].edges.begin(), nodes_[node].edges.end(),
                      [&](int e) { return edges_[e].skeleton.steps == sk.steps; }))
        continue;  // the CMTG of a node is built the same way every time: same action ids
      ++result_.stats.skeletons_generated;
      Edge e;
      e.graph = graph;
      e.excluded = batch.excluded;
      e.skeleton = sk;
      e.prior = 1.0 / std::max(1, sk.moved_objects());
      edges_.push_back(e);
      nodes_[node].edges.push_back(static_cast<int>(edges_.size()) - 1);
      if (best.first == 0 || sk.time_steps() < best.first) best = {sk.time_steps(), sk.moved_objects()};
    }
    if (node == 0 && best.first > 0 && (root_bound_.first == 0 || best < root_bound_)) root_bound_ = best;
    return best;
  }

  double ucb(const Node& d, const Edge& e) const {
    return e.value / (e.visits + 1) + scene_.settings().mcts_c * e.prior * std::sqrt(d.visits) / (e.visits + 1);
  }

  enum class Pick { kDispatched, kBusy, kSpent };

  /// An edge can be selected when it is open, not being grounded, and either unevaluated or
  /// leading to a node with something selectable (or to a spent node, to close it).
  bool selectable(int edge) const {
    const Edge& e = edges_[edge];
    if (e.closed || e.pending) return false;
    if (e.child < 0) return true;
    if (nodes_[e.child].expanding) return false;
    bool any_open = false;
    for (int c : nodes_[e.child].edges) {
      if (edges_[c].closed) continue;
      any_open = true;
      if (selectable(c)) return true;
    }
    return !any_open && !nodes_[e.child].extending;
  }

  /// Selection down to an unevaluated edge, which is sent to the backend with a virtual
  /// loss on its path. Spent nodes met on the way close the edge that led to them.
  Pick dispatch() {
    for (;;) {
      std::vector<int> path_nodes{0}, path_edges;
      int node = 0;
      bool restart = false;
      for (;;) {
        complete_batch(node);
        Node& d = nodes_[node];
        bool any_open = false;
        int best = -1;
        double best_value = -1e18;
        for (int e : d.edges) {
          if (edges_[e].closed) continue;
          any_open = true;
          if (selectable(e) && ucb(d, edges_[e]) > best_value) best_value = ucb(d, edges_[e]), best = e;
        }
        if (!any_open && d.extending) return Pick::kBusy;  // more skeletons are coming
        if (!any_open) {                                   // everything below is spent: close the edge that led here
          d.terminal = true;
          if (path_edges.empty()) return Pick::kSpent;
          edges_[path_edges.back()].closed = true;
          restart = true;
          break;
        }
        if (best < 0) return Pick::kBusy;  // only edges being grounded are left here
        path_edges.push_back(best);
        if (edges_[best].child < 0) break;
        node = edges_[best].child;
        path_nodes.push_back(node);
      }
      if (restart) continue;
      const int edge = path_edges.back();
      for (int e : path_edges) ++edges_[e].visits;
      for (int n : path_nodes) ++nodes_[n].visits;
      edges_[edge].pending = true;
      GroundingJob job;
      job.graph = edges_[edge].graph;
      job.targets = edges_[edge].graph->targets;
      job.excluded = edges_[edge].excluded;
      job.skeleton = edges_[edge].skeleton;
      job.future = nodes_[path_nodes.back()].sequence;
      const std::uint64_t seed = round_ == 0
                                     ? scene_.settings().seed
                                     : mix_seed(scene_.settings().seed, 0x5245u + static_cast<std::uint64_t>(round_));
      job.seed = mix_seed(seed, static_cast<std::uint64_t>(edge));
      in_flight_[edge] = {path_nodes, path_edges};
      dispatched_at_[edge] = Clock::now();
      backend_.start(edge, std::move(job), job_deadline_.capped(slice_of(edge)));
      return Pick::kDispatched;
    }
  }

  /// Evaluation result of one edge: the new node, its reward, and backpropagation (the
  /// visits were counted at dispatch).
  void complete(GroundingDone done) {
    const int edge_index = done.ticket;
    auto it = in_flight_.find(edge_index);
    if (it == in_flight_.end()) return;  // a duplicate
    const InFlight path = std::move(it->second);
    in_flight_.erase(it);
    edges_[edge_index].pending = false;
    result_.stats.grounding_seconds += since(dispatched_at_[edge_index]);
    ++result_.stats.groundings;
    if (done.error.empty() && done.result.cut_short && !options_.deadline.expired()) {
      // Its slice ran out, not the search's time: the edge stays open for a later, longer try,
      // and its visit without reward makes the other edges come first.
      ++result_.stats.groundings_cut_short;
      note_stuck(edge_index, "a grounding ran out of its slice of " +
                                 number_text(std::round(slice_of(edge_index) * 10) / 10) + " s");
      ++edges_[edge_index].slices;
      return;
    }
    if (!done.error.empty()) {
      last_error_ = done.error;
      done.result = GroundingResult{};
    }
    const std::optional<double> reward = evaluate(edge_index, std::move(done.result), path);
    if (reward)
      for (int e : path.path_edges) edges_[e].value += *reward;
  }

  /// The edge's reward, or nothing when it comes later (an asynchronous expansion).
  std::optional<double> evaluate(int edge_index, GroundingResult g, const InFlight& path) {
    const double alpha = scene_.settings().mcts_alpha;
    nodes_.push_back({std::make_shared<GroundedSequence>(std::move(g.sequence)), {}, 0, false});
    const int head = static_cast<int>(nodes_.size()) - 1;
    edges_[edge_index].child = head;
    const GroundedSequence& s = *nodes_[head].sequence;
    switch (g.outcome) {
      case GroundingResult::Outcome::kFailure:
        ++result_.stats.grounding_failures;
        note_stuck(edge_index, g.reason.empty() ? "the grounding failed" : g.reason);
        nodes_[head].terminal = true;
        edges_[edge_index].closed = true;
        return 0.0;
      case GroundingResult::Outcome::kComplete: {
        ++result_.stats.grounding_complete;
        nodes_[head].terminal = true;
        edges_[edge_index].closed = true;
        if (!accept(s)) return 0.0;
        return 1.0 + alpha / std::max(1, moved_count(s));
      }
      case GroundingResult::Outcome::kPartial: {
        ++result_.stats.grounding_partial;
        // With groundings running in parallel, the MIP of the new node runs beside them;
        // alone, it runs here (the search stays sequential and deterministic).
        if (backend_.capacity() > 1) {
          expand_async(head, edge_index, path, g.to_relocate);
          return std::nullopt;
        }
        const auto [steps, moved] = expand(head, g.to_relocate);
        return partial_reward(head, edge_index, steps, moved, g.to_relocate);
      }
    }
    return 0.0;
  }

  /// Reward of a partial grounding whose node's shortest skeleton has `steps` time steps
  /// and moves `moved` objects; with no skeleton the node is a dead end.
  double partial_reward(int node, int edge, int steps, int moved, const std::vector<int>& to_relocate) {
    if (steps == 0) {
      std::string names;
      for (int o : to_relocate) names += (names.empty() ? "" : ", ") + scene_.objects()[o].name;
      note_stuck(edge, "its partial grounding left " + names + " to relocate, and no skeleton moves them");
      nodes_[node].terminal = true;
      edges_[edge].closed = true;
      return 0.0;
    }
    const GroundedSequence& s = *nodes_[node].sequence;
    const double len = static_cast<double>(s.size());
    return len / (len + steps) + scene_.settings().mcts_alpha / (moved_count(s) + moved);
  }

  /// The time the next grounding of `edge` may take: the first slice, doubled for every
  /// earlier grounding of it that its slice stopped.
  double slice_of(int edge) const { return std::ldexp(slice_s_, std::min(edges_[edge].slices, 30)); }

  /// The actions of a skeleton, step by step: "[M3 R1 | M4 R1 | M1 R1->R2]".
  std::string describe(const Edge& e) const {
    std::string out = "[";
    for (std::size_t t = 0; t < e.skeleton.steps.size(); ++t) {
      if (t > 0) out += " | ";
      for (std::size_t k = 0; k < e.skeleton.steps[t].size(); ++k) {
        const CmtgAction& a = e.graph->actions[static_cast<std::size_t>(e.skeleton.steps[t][k])];
        out += (k > 0 ? ", " : "") + scene_.objects()[a.object].name + " " + scene_.robots()[a.pick_robot].name;
        if (a.handover()) out += "->" + scene_.robots()[a.place_robot].name;
      }
    }
    return out + "]";
  }

  /// Records what stopped the grounding of `edge` (for the report of a search that runs out of time).
  void note_stuck(int edge, const std::string& what) { ++stuck_["skeleton " + describe(edges_[edge]) + ": " + what]; }

  /// The most frequent of the recorded stops, with its count, or "".
  std::string stuck_on() const {
    const auto it = std::max_element(stuck_.begin(), stuck_.end(),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
    if (it == stuck_.end()) return "";
    return it->first + " (" + std::to_string(it->second) + (it->second == 1 ? " time)" : " times)");
  }

  /// Validates a complete plan independently and keeps it when it beats the best one.
  bool accept(const GroundedSequence& s) {
    const auto t0 = Clock::now();
    proto::Plan plan = to_plan(scene_, s);
    const ValidationReport report = validate_plan(scene_, plan);
    result_.stats.validation_seconds += since(t0);
    if (!report.valid) {
      ++result_.stats.plans_rejected_by_validator;
      last_rejection_ = report.violations.front().to_string();
      // For diagnosis: the last rejected plan, when asked for.
      if (const char* path = std::getenv("GTAMP_REJECTED_PLAN")) write_json_file(path, plan);
      return false;
    }
    const int steps = static_cast<int>(s.size()), moved = moved_count(s);
    const bool better =
        !result_.found || steps < result_.time_steps || (steps == result_.time_steps && moved < result_.moved_objects);
    if (better) {
      if (!result_.found) result_.seconds_to_first = since(start_);
      result_.found = true;
      result_.plan = std::move(plan);
      result_.time_steps = steps;
      result_.moved_objects = moved;
      result_.seconds_to_best = since(start_);
      if (options_.progress) options_.progress(result_, true);
    }
    return true;
  }

  /// No plan can have fewer time steps than the root's shortest skeleton, nor fewer moved
  /// objects at that length.
  bool best_is_optimal() const {
    return result_.found && !nodes_[0].extending && result_.time_steps == root_bound_.first &&
           result_.moved_objects <= root_bound_.second;
  }

  SearchResult finish() {
    result_.root_skeleton_steps = root_bound_.first, result_.root_skeleton_moved = root_bound_.second;
    if (!result_.found) {
      if (result_.no_plan_reason == proto::NO_PLAN_REASON_NONE)
        result_.no_plan_reason = no_plan_reason(result_.exhausted, options_.deadline);
      const auto& st = result_.stats;
      const std::string cause = result_.message.empty() ? "" : result_.message + "; ";
      result_.message = cause + "no plan found: " + std::to_string(st.skeletons_generated) + " skeletons generated, " +
                        std::to_string(st.groundings) + " grounded (" + std::to_string(st.grounding_failures) +
                        " failed, " + std::to_string(st.grounding_partial) + " partial, " +
                        std::to_string(st.grounding_complete) + " complete, " +
                        std::to_string(st.groundings_cut_short) + " cut short at the end of their slice, " +
                        std::to_string(st.plans_rejected_by_validator) + " rejected by the validator)" +
                        (result_.exhausted ? "; every branch was tried" : "; the time budget ran out") +
                        (stuck_.empty() ? "" : "; most often stuck on " + stuck_on()) +
                        (last_rejection_.empty() ? "" : "; last rejection: " + last_rejection_) +
                        (last_error_.empty() ? "" : "; last worker error: " + last_error_);
    }
    return result_;
  }

  const Scene& scene_;
  SearchBackend& backend_;
  SearchOptions options_;
  Clock::time_point start_;
  int round_ = 0;
  CancelToken stop_jobs_;  ///< cancels the groundings still in flight when the search ends
  Deadline job_deadline_;
  double slice_s_;  ///< the first slice of every grounding (SearchOptions::grounding_slice_s)
  std::map<int, InFlight> in_flight_;
  std::vector<Expansion> expansions_;
  std::map<int, Clock::time_point> dispatched_at_;
  std::string last_error_;
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  std::pair<int, int> root_bound_{0, 0};
  std::string last_rejection_;
  std::map<std::string, int> stuck_;  ///< what stopped groundings (skeleton, step, cause) -> times
  SearchResult result_;
};

}  // namespace

SearchResult search_plan(const Scene& scene, const proto::PredicateTable& predicates, const SearchOptions& options) {
  LocalBackend backend(scene, predicates, options.grounding_threads);
  return search_plan(scene, backend, options);
}

namespace {

/// Remembers the skeleton batches of a search for its restarts: a batch depends only on the
/// objects to move and those excluded, not on the grounding seeds, so a restart need not
/// solve its MIPs again (on 4-6 arms they were most of each round). A batch cut short by the
/// deadline is not kept.
class BatchCache final : public SearchBackend {
 public:
  explicit BatchCache(SearchBackend& inner) : inner_(inner) {}
  SkeletonBatch skeletons(const std::vector<int>& targets, const std::vector<int>& excluded, const Deadline& deadline,
                          int limit) override {
    const auto key = std::make_pair(targets, excluded);
    {
      std::lock_guard lock(mutex_);
      // A kept batch answers any request for no more skeletons than it was asked for.
      if (auto it = cache_.find(key); it != cache_.end() && covers(it->second.limit, limit)) {
        SkeletonBatch batch = it->second.batch;
        if (limit > 0 && static_cast<int>(batch.skeletons.size()) > limit) batch.skeletons.resize(limit);
        return batch;
      }
    }
    SkeletonBatch batch = inner_.skeletons(targets, excluded, deadline, limit);
    if (!deadline.expired()) {
      std::lock_guard lock(mutex_);
      auto it = cache_.find(key);
      if (it == cache_.end())
        cache_.emplace(key, Kept{batch, limit});
      else if (covers(limit, it->second.limit))
        it->second = Kept{batch, limit};
    }
    return batch;
  }
  int capacity() const override { return inner_.capacity(); }
  void start(int ticket, GroundingJob job, const Deadline& deadline) override {
    inner_.start(ticket, std::move(job), deadline);
  }
  std::optional<GroundingDone> wait(const Deadline& deadline) override { return inner_.wait(deadline); }
  const proto::PredicateTable* predicate_table() const override { return inner_.predicate_table(); }

 private:
  struct Kept {
    SkeletonBatch batch;
    int limit;  ///< what it was asked for (0: a whole batch)
  };
  /// A batch asked for with limit `kept` holds the answer for limit `asked`.
  static bool covers(int kept, int asked) { return kept == 0 || (asked > 0 && asked <= kept); }

  SearchBackend& inner_;
  std::mutex mutex_;
  std::map<std::pair<std::vector<int>, std::vector<int>>, Kept> cache_;
};

}  // namespace

proto::NoPlanReason no_plan_reason(bool exhausted, const Deadline& deadline) {
  if (exhausted) return proto::NO_PLAN_SEARCH_EXHAUSTED;
  return deadline.cancelled() ? proto::NO_PLAN_CANCELLED : proto::NO_PLAN_TIME_BUDGET;
}

SearchResult search_plan(const Scene& scene, SearchBackend& inner, const SearchOptions& options) {
  const auto start = options.started.value_or(Clock::now());
  BatchCache backend(inner);
  SearchResult result = Search(scene, backend, options, 0, start).run();
  // Groundings sample placements and motions at random, so skeletons that all failed may
  // ground with other samples: while time is left, search again with new seeds (the paper
  // names running out of skeletons as its main cause of failure, Sec. 5.3). A root without
  // skeletons is final.
  for (int round = 1; round <= options.max_restarts && !result.found && result.exhausted &&
                      result.stats.skeletons_generated > 0 && !options.deadline.expired();
       ++round) {
    result = Search(scene, backend, options, round, start, result.stats).run();
  }
  if (!result.found && result.restarts > 0)
    result.message +=
        "; " + std::to_string(result.restarts + 1) + " rounds with new grounding seeds (counts above: all rounds)";
  return result;
}

}  // namespace gtamp
