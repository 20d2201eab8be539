#pragma once
/// The master of the planning service: accepts problems from any number of clients, runs one
/// MCTS per problem with its predicates, skeletons and groundings computed by workers,
/// streams progress and returns the best validated plan. Workers that go silent have their
/// jobs re-sent; a result that arrives twice counts once; a job that keeps failing fails
/// its problem with the worker's message.
#include <memory>

#include "gtamp/service/dds.hpp"

namespace gtamp::service {

/// Problems served at the same time by default; later ones wait in the order they came.
inline constexpr int kMaxRunningProblems = 8;

class Master {
 public:
  explicit Master(Participant& participant, int max_running = kMaxRunningProblems);
  ~Master();  ///< cancels every running problem, drops the waiting ones, waits for their threads
  Master(const Master&) = delete;
  Master& operator=(const Master&) = delete;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gtamp::service
