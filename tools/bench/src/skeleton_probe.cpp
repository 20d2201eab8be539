// skeleton_probe P.json [TABLE.json]: how long the skeleton MIP (Sec. 4.2.1) takes on the
// root CMTG of a problem, one time-step limit T at a time (each capped at 120 s), to tell a
// slow MIP from an infeasible one. TABLE.json is a saved `gtamp predicates --json` table.
#include <chrono>
#include <cstdio>

#include "gtamp/core/error.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/solver/cmtg.hpp"
#include "gtamp/solver/skeleton_mip.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: skeleton_probe P.json [TABLE.json]\n");
    return 2;
  }
  try {
    const auto scene = gtamp::Scene::load(argv[1]);
    gtamp::proto::PredicateTable table;
    if (argc > 2)
      gtamp::read_json_file(argv[2], table);
    else
      table = gtamp::compute_predicates(scene, gtamp::Deadline::in(300));
    std::vector<int> goals;
    for (const auto& [o, r] : scene.goal()) goals.push_back(o);
    const auto graph = gtamp::build_cmtg(scene, table, goals);
    int handovers = 0, block_edges = 0;
    for (const auto& a : graph.actions) {
      handovers += a.handover();
      block_edges += static_cast<int>(a.pick_blockers.size() + a.place_blockers.size());
    }
    std::printf("%s: CMTG with %zu objects, %zu actions (%d handovers), %d block edges\n", argv[1],
                graph.objects.size(), graph.actions.size(), handovers, block_edges);
    for (int t = 1; t <= scene.settings().max_time_steps; ++t) {
      gtamp::SkeletonOptions o;
      o.max_time_steps = t;
      o.max_skeletons = 1;
      o.deadline = gtamp::Deadline::in(120);
      const auto t0 = std::chrono::steady_clock::now();
      const auto sk = gtamp::solve_skeletons(graph, o);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("T <= %d: %s in %.2f s", t,
                  sk.empty() ? (o.deadline.expired() ? "cut by the 120 s cap" : "none") : "found", s);
      if (!sk.empty()) std::printf(" (%d steps, %d objects moved)", sk[0].time_steps(), sk[0].moved_objects());
      std::printf("\n");
      std::fflush(stdout);
      if (!sk.empty()) break;
    }
  } catch (const gtamp::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
