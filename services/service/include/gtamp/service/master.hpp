#pragma once
/// The master of the planning service: accepts problems from any number of clients, runs one
/// MCTS per problem with its predicates, skeletons and groundings computed by workers,
/// streams progress and returns the best validated plan. Workers that go silent have their
/// jobs re-sent; a result that arrives twice counts once; a job that keeps failing fails
/// its problem with the worker's message. Every accepted problem, its state, best plan so far
/// and final reply are written to a job store (JobStore), so that a restarted master resumes
/// the unfinished ones and answers for the finished ones; a problem whose waiting client stops
/// renewing its lease is cancelled unless it was submitted detached.
#include <memory>
#include <string>

#include "gtamp/service/dds.hpp"
#include "gtamp/service/protocol.hpp"

namespace gtamp::service {

/// Problems served at the same time by default; later ones wait in the order they came.
inline constexpr int kMaxRunningProblems = 8;

/// Seconds a finished problem stays in the job store by default (one day).
inline constexpr double kKeepFinishedS = 24 * 3600.0;

struct MasterOptions {
  int max_running = kMaxRunningProblems;
  /// The job store's file; ":memory:" keeps it in this process only (nothing survives).
  std::string store = ":memory:";
  double keep_finished_s = kKeepFinishedS;  ///< finished problems older than this are deleted
  double lease_s = kLeaseS;                 ///< a waiting client's lease (see protocol.hpp)
};

class Master {
 public:
  /// A master with an in-memory job store.
  explicit Master(Participant& participant, int max_running = kMaxRunningProblems);
  /// Opens (or creates) the job store first and resumes its unfinished problems from the
  /// start; throws StoreError when the store cannot be opened.
  Master(Participant& participant, const MasterOptions& options);
  ~Master();  ///< cancels every running problem, drops the waiting ones, waits for their threads
  Master(const Master&) = delete;
  Master& operator=(const Master&) = delete;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gtamp::service
