#pragma once
/// Where the MCTS gets its skeletons and runs its groundings: in this process (threads) or
/// on remote workers (the DDS service implements the same port). The search never sees
/// the transport.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "gtamp/grounding/grounding.hpp"
#include "gtamp/solver/cmtg.hpp"
#include "gtamp/solver/skeleton_mip.hpp"

namespace gtamp {

/// The CMTG for moving `targets` in front of a sequence that moved `excluded`, and its
/// skeletons in order of (time steps, moved objects).
struct SkeletonBatch {
  std::shared_ptr<const Cmtg> graph;
  std::vector<int> excluded;
  std::vector<Skeleton> skeletons;
};

/// One skeleton edge to ground in front of an already grounded sequence.
struct GroundingJob {
  std::shared_ptr<const Cmtg> graph;
  std::vector<int> targets, excluded;  ///< what `graph` was built from (remote workers rebuild it)
  Skeleton skeleton;
  std::shared_ptr<const GroundedSequence> future;
  std::uint64_t seed = 0;
};

/// A finished grounding; `error` is set when it could not be run at all (the search then
/// treats the edge as failed and reports the error).
struct GroundingDone {
  int ticket = -1;
  GroundingResult result;
  std::string error;
};

class SearchBackend {
 public:
  virtual ~SearchBackend() = default;
  /// Builds the CMTG and solves the skeleton MIP (blocking) for at most `limit` skeletons
  /// (0: the scene's `max_skeletons`). Throws on a transport failure.
  virtual SkeletonBatch skeletons(const std::vector<int>& targets, const std::vector<int>& excluded,
                                  const Deadline& deadline, int limit) = 0;
  /// Groundings the search should keep in flight at once.
  virtual int capacity() const = 0;
  /// Starts grounding `job` and returns at once; its result comes from `wait` with `ticket`.
  virtual void start(int ticket, GroundingJob job, const Deadline& deadline) = 0;
  /// One finished grounding, or nothing when `deadline` expired first.
  virtual std::optional<GroundingDone> wait(const Deadline& deadline) = 0;
  /// The merged predicate table the skeletons come from, when this backend holds it (the
  /// search then names the cause of a goal object without skeletons before any MIP runs).
  virtual const proto::PredicateTable* predicate_table() const { return nullptr; }
};

/// Everything in this process: the MIP on the caller's thread, groundings on `threads`
/// worker threads (1 = on the caller's thread inside `wait`, fully deterministic).
class LocalBackend final : public SearchBackend {
 public:
  LocalBackend(const Scene& scene, const proto::PredicateTable& predicates, int threads = 1);
  ~LocalBackend() override;
  LocalBackend(const LocalBackend&) = delete;
  LocalBackend& operator=(const LocalBackend&) = delete;

  SkeletonBatch skeletons(const std::vector<int>& targets, const std::vector<int>& excluded, const Deadline& deadline,
                          int limit) override;
  int capacity() const override { return threads_; }
  void start(int ticket, GroundingJob job, const Deadline& deadline) override;
  std::optional<GroundingDone> wait(const Deadline& deadline) override;
  const proto::PredicateTable* predicate_table() const override { return &predicates_; }

 private:
  struct Pending {
    int ticket;
    GroundingJob job;
    Deadline deadline;
  };
  GroundingDone run(const Pending& p) const;
  void work();

  const Scene& scene_;
  const proto::PredicateTable& predicates_;
  int threads_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Pending> queue_;
  std::deque<GroundingDone> done_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

/// Builds the CMTG and solves its skeleton MIP with the scene's settings, for at most
/// `limit` skeletons (0: `max_skeletons`); what both the local backend and the solver
/// service run.
SkeletonBatch solve_skeleton_batch(const Scene& scene, const proto::PredicateTable& predicates,
                                   const std::vector<int>& targets, const std::vector<int>& excluded,
                                   const Deadline& deadline, int limit = 0);

}  // namespace gtamp
