#pragma once
/// A master and N workers of each kind in this process, over the same DDS services as the
/// daemons (intra-process delivery): the embedded default of `gtamp plan`.
#include <memory>
#include <vector>

#include "gtamp/service/client.hpp"
#include "gtamp/service/master.hpp"
#include "gtamp/service/worker.hpp"

namespace gtamp::service {

class EmbeddedCluster {
 public:
  /// `config.cluster` should be unique (e.g. "embedded-<random>") so that other clusters on
  /// the domain stay apart. `workers` per kind, at least 1.
  EmbeddedCluster(const DdsConfig& config, int workers);
  /// With a given number of workers of each kind (0 leaves that kind to other processes), and
  /// a master that serves at most `max_running` problems at a time.
  EmbeddedCluster(const DdsConfig& config, int predicate_workers, int solver_workers, int grounding_workers,
                  int max_running = kMaxRunningProblems);
  ~EmbeddedCluster();
  Participant& participant() { return *participant_; }

 private:
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<Master> master_;
  std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace gtamp::service
