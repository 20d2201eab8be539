// Alg. 1 (CBTAMP-PRM): uniform plus bridge-test samples (OMPL's samplers, seeded), a
// sampling distance between samples, k nearest neighbours within the casting distance.
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/samplers/BridgeTestValidStateSampler.h>
#include <ompl/base/samplers/UniformValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <memory>

#include "detail.hpp"
#include "gtamp/core/rng.hpp"

namespace gtamp::nav::detail {

namespace {

namespace ob = ompl::base;

// OMPL's samplers draw from a per-sampler RNG; this one is seeded so that a run repeats.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

void connect(const World& world, Roadmap& roadmap, int q, const RoadmapParams& params) {
  std::vector<std::pair<double, int>> near;
  for (int i = 0; i < static_cast<int>(roadmap.nodes.size()); ++i) {
    if (i == q) continue;
    const double d = dist(roadmap.nodes[q], roadmap.nodes[i]);
    if (d < params.casting_distance) near.emplace_back(d, i);
  }
  const std::size_t k = std::min<std::size_t>(near.size(), static_cast<std::size_t>(params.k));
  std::partial_sort(near.begin(), near.begin() + static_cast<long>(k), near.end());
  for (std::size_t j = 0; j < k; ++j) {
    const int o = near[j].second;
    bool exists = false;
    for (const auto& [v, w] : roadmap.adj[q]) exists = exists || v == o;
    if (!exists && world.segment_ok(roadmap.nodes[q], roadmap.nodes[o], params.radius))
      roadmap.add_edge(q, o, near[j].first);
  }
}

}  // namespace

Roadmap build_prm(const World& world, const RoadmapParams& params, const std::vector<Vec2>& anchors,
                  std::vector<int>& anchor_nodes) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, world.xmin);
  bounds.setHigh(0, world.xmax);
  bounds.setLow(1, world.ymin);
  bounds.setHigh(1, world.ymax);
  space->setBounds(bounds);
  Rng rng(params.seed);
  const auto sampler_seed = static_cast<std::uint32_t>(rng.fork() & 0xffffffffu);
  space->setStateSamplerAllocator(
      [sampler_seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, sampler_seed); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const double radius = params.radius;
  si->setStateValidityChecker([&world, radius](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return world.point_ok({v->values[0], v->values[1]}, radius);
  });
  si->setup();
  ob::UniformValidStateSampler uniform(si.get());
  ob::BridgeTestValidStateSampler bridge(si.get());
  bridge.setStdDev(2.0 * radius);
  bridge.setNrAttempts(20);
  ob::ScopedState<ob::RealVectorStateSpace> state(space);

  Roadmap roadmap;
  const double sd2 = params.sampling_distance * params.sampling_distance;
  const long max_draws = 200L * params.samples + 1000;
  for (long draw = 0; draw < max_draws && static_cast<int>(roadmap.nodes.size()) < params.samples; ++draw) {
    if (draw % 256 == 0 && params.deadline.expired()) return roadmap;
    const bool use_bridge = rng.uniform(0, 1) < params.bridge_fraction;
    const bool ok = use_bridge ? bridge.sample(state.get()) : uniform.sample(state.get());
    if (!ok) continue;
    const Vec2 q{state[0], state[1]};
    bool far = true;
    for (const auto& p : roadmap.nodes)
      if (dot(p - q, p - q) <= sd2) {
        far = false;
        break;
      }
    if (far) roadmap.add_node(q);
  }
  for (int q = 0; q < static_cast<int>(roadmap.nodes.size()); ++q) {
    if (q % 64 == 0 && params.deadline.expired()) return roadmap;
    connect(world, roadmap, q, params);
  }
  anchor_nodes.clear();
  for (const auto& a : anchors) {
    const int q = roadmap.add_node(a);
    anchor_nodes.push_back(q);
    connect(world, roadmap, q, params);
  }
  return roadmap;
}

}  // namespace gtamp::nav::detail
