#include "gtamp/service/cluster.hpp"

#include <algorithm>

#include "gtamp/service/protocol.hpp"

namespace gtamp::service {

EmbeddedCluster::EmbeddedCluster(const DdsConfig& config, int workers)
    : EmbeddedCluster(config, workers, workers, workers) {}

EmbeddedCluster::EmbeddedCluster(const DdsConfig& config, int predicate_workers, int solver_workers,
                                 int grounding_workers, int max_running)
    : participant_(std::make_unique<Participant>(config, "embedded")) {
  master_ = std::make_unique<Master>(*participant_, max_running);
  const std::string tag = random_id(4);
  const std::pair<const char*, int> kinds[] = {
      {kPredicates, predicate_workers}, {kSolver, solver_workers}, {kGrounder, grounding_workers}};
  for (const auto& [kind, count] : kinds)
    for (int i = 0; i < count; ++i)
      workers_.push_back(
          std::make_unique<Worker>(*participant_, kind, std::string(kind) + "-" + tag + "-" + std::to_string(i)));
}

EmbeddedCluster::~EmbeddedCluster() {
  for (auto& w : workers_) w->stop();
  master_.reset();
  workers_.clear();
}

}  // namespace gtamp::service
