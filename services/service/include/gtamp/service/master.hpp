#pragma once
/// The master of the planning service: accepts problems from any number of clients, runs one
/// MCTS per problem with its predicates, skeletons and groundings computed by workers,
/// streams progress and returns the best validated plan. Workers that go silent have their
/// jobs re-sent; a result that arrives twice counts once; a job that keeps failing fails
/// its problem with the worker's message.
#include <memory>

#include "gtamp/service/dds.hpp"

namespace gtamp::service {

class Master {
 public:
  explicit Master(Participant& participant);
  ~Master();  ///< cancels every running problem and waits for their threads
  Master(const Master&) = delete;
  Master& operator=(const Master&) = delete;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gtamp::service
