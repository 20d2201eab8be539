// `gtamp generate pa|bo|family`: seeded benchmark instances written as problem JSON files.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "gtamp/instances/generators.hpp"

namespace {

struct GenerateArgs {
  gtamp::instances::PackagingSpec pa;
  std::uint64_t seed = 1;
  std::string family;
  std::string output;
  std::string robots_dir = GTAMP_SOURCE_DIR "/robots";
};

int write(const gtamp::proto::Problem& problem, const GenerateArgs& a) {
  gtamp::instances::write_checked(problem, a.output);
  std::printf("%s: %s (%d robots, %d movable objects, %d goal terms; valid)\n", a.output.c_str(),
              problem.name().c_str(), problem.robots_size(), problem.movable_objects_size(), problem.goal_size());
  return gtamp::cli::kOk;
}

}  // namespace

void gtamp::cli::add_generate_commands(CLI::App& app, gtamp::cli::CommandTable& commands) {
  auto args = std::make_shared<GenerateArgs>();
  auto* gen = app.add_subcommand("generate", "Write a seeded benchmark instance (Sec. 5.2) as a problem JSON file");
  gen->require_subcommand(1);
  auto common = [&](CLI::App* sub) {
    sub->add_option("--seed", args->seed, "instance seed (also written as settings.seed)")->capture_default_str();
    sub->add_option("-o,--output", args->output, "problem JSON to write")->required();
    sub->add_option("--robots-dir", args->robots_dir, "folder holding the URDFs (written relative to the output)")
        ->capture_default_str();
  };
  auto* pa = gen->add_subcommand("pa", "Packaging: Kinova arms at a table, 1 start region, 3 goal boxes");
  pa->add_option("--goals", args->pa.goals, "goal objects (M1 is a bar, the rest cubes)")->capture_default_str();
  pa->add_option("--others", args->pa.others, "other movable objects: PA5 = 2, PA7 = 4, PA10 = 7, Table 2 = 13")
      ->capture_default_str();
  pa->add_option("--robots", args->pa.robots, "arms, 2..8")->capture_default_str();
  common(pa);
  auto* bo = gen->add_subcommand("bo", "Box moving BO8: 2 mobile bases, 2 rooms, 2 goal and 6 other boxes");
  common(bo);
  auto* fam = gen->add_subcommand("family", "A named family: pa5 pa7 pa10 bo8 t2_r2 .. t2_r6");
  fam->add_option("name", args->family, "family name")->required();
  common(fam);

  commands.add(gen, [args, pa, bo, fam] {
    const std::string urdf = gtamp::instances::relative_urdf_dir(args->robots_dir, args->output);
    if (*pa) {
      args->pa.seed = args->seed;
      args->pa.robots_dir = args->robots_dir;
      return write(gtamp::instances::generate_packaging(args->pa, urdf), *args);
    }
    if (*bo) return write(gtamp::instances::generate_box_moving({args->seed}, urdf), *args);
    if (*fam) return write(gtamp::instances::generate_family(args->family, args->seed, urdf, args->robots_dir), *args);
    return static_cast<int>(gtamp::cli::kBadInput);
  });
}
