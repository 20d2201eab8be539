// Payloads as the daemons decode them off DDS: the first byte picks the message, the rest is
// its Protobuf bytes. Each case runs the decoding a daemon does before it computes anything
// (problems resolved with no disk access; skeletons, plans and replies checked against
// examples/tiny.json and its predicate table). Any input must end in a value or an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "gtamp.pb.h"
#include "gtamp/core/deadline.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/manipulation/manipulator.hpp"
#include "gtamp/navigation/problem.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/problem/scene.hpp"
#include "gtamp/service/codec.hpp"
#include "gtamp/solver/cmtg.hpp"
#include "navigation.pb.h"

namespace {

struct Fixture {
  gtamp::Scene scene = gtamp::Scene::load(GTAMP_SOURCE_DIR "/examples/tiny.json");
  gtamp::proto::PredicateTable table = gtamp::compute_predicates(scene, gtamp::Deadline::in(120.0));
};

template <typename Message>
bool parse(Message& m, const std::string& bytes) {
  return m.ParseFromString(bytes);
}

void decode(std::uint8_t kind, const std::string& bytes) {
  static const Fixture fx;
  using namespace gtamp;
  switch (kind % 8) {
    case 0: {  // master: a submission
      proto::SubmitRequest m;
      if (parse(m, bytes)) (void)Scene::from_received(m.problem(), "fuzz");
      break;
    }
    case 1: {  // worker: a problem bundle
      proto::ProblemBundle m;
      if (parse(m, bytes)) (void)Scene::from_received(m.problem(), "fuzz");
      break;
    }
    case 2: {  // worker: a skeleton job (its graph; the MIP is not run)
      proto::SkeletonJob m;
      if (parse(m, bytes))
        (void)build_cmtg(fx.scene, fx.table, {m.targets().begin(), m.targets().end()},
                         {m.excluded().begin(), m.excluded().end()});
      break;
    }
    case 3: {  // worker: a grounding job (graph, skeleton, future sequence; not grounded)
      proto::GroundJob m;
      if (!parse(m, bytes)) break;
      const Cmtg graph = build_cmtg(fx.scene, fx.table, {m.targets().begin(), m.targets().end()},
                                    {m.excluded().begin(), m.excluded().end()});
      (void)service::skeleton_from_proto(m.skeleton(), graph);
      Manipulator manipulator(fx.scene, m.seed());
      (void)service::sequence_from_plan(fx.scene, m.future(), &manipulator);
      break;
    }
    case 4: {  // master: a skeleton reply for the goal's graph
      proto::SkeletonReply m;
      if (!parse(m, bytes)) break;
      std::vector<int> targets;
      for (const auto& [object, region] : fx.scene.goal()) targets.push_back(object);
      const Cmtg graph = build_cmtg(fx.scene, fx.table, targets, {});
      for (const auto& s : m.skeletons()) (void)check_skeleton(graph, service::skeleton_from_proto(s, graph));
      break;
    }
    case 5: {  // master: a grounding reply
      proto::GroundReply m;
      if (parse(m, bytes)) (void)service::grounding_from_proto(fx.scene, m);
      break;
    }
    case 6: {  // worker: a navigation job
      proto::NavigationJob m;
      if (parse(m, bytes)) nav::check_problem(m.problem(), "fuzz");
      break;
    }
    case 7: {  // master: a predicate table from a worker
      proto::PredicateTable m;
      if (parse(m, bytes)) (void)build_cmtg(fx.scene, m, {fx.scene.goal().front().first}, {});
      break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  try {
    decode(data[0], std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  } catch (const gtamp::InputError&) {
  }
  return 0;
}
