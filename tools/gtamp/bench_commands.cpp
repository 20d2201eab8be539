// `gtamp bench`: Tables 1 and 2 of the paper on generated instances (or given problem files),
// each trial in its own child process (`gtamp bench-trial`, hidden) so that a planner that
// overruns its deadline or crashes is killed and counted as a failure without taking the
// run down with it.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <thread>

#include "commands.hpp"
#include "gtamp/bench/harness.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/instances/generators.hpp"

namespace {

namespace fs = std::filesystem;

struct BenchArgs {
  std::vector<std::string> families, problems, planners = {"ours"};
  int trials = 20;
  double timeout = 120, grace = 10;
  int jobs = 0;
  std::uint64_t instance_seed = 1, trial_seed = 1000;
  bool anytime = false, quiet = false;
  std::string out = "out/bench/run";
  std::string robots_dir = GTAMP_SOURCE_DIR "/robots";
  std::string command;
  // bench-trial
  gtamp::bench::TrialSpec trial;
  std::string result;
};

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw gtamp::InputError(path.string(), "", "cannot write");
}

// The command as typed, from /proc/self/cmdline (arguments joined by spaces, program as "gtamp").
std::string command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), out = "gtamp";
  std::size_t pos = all.find('\0');
  while (pos != std::string::npos && pos + 1 < all.size()) {
    const std::size_t end = all.find('\0', pos + 1);
    out += " " + all.substr(pos + 1, end - pos - 1);
    pos = end;
  }
  return out;
}

int run_bench(BenchArgs& a) {
  for (const auto& p : a.planners)
    if (std::find(gtamp::bench::planner_names().begin(), gtamp::bench::planner_names().end(), p) ==
        gtamp::bench::planner_names().end())
      throw gtamp::InputError("bench", "--planner", "unknown planner '" + p + "' (known: ours, ap1, ap2)");
  if (a.families.empty() && a.problems.empty())
    throw gtamp::InputError("bench", "--family", "give --family and/or --problem");
  if (a.trials < 1) throw gtamp::InputError("bench", "--trials", "must be at least 1");
  if (!(a.timeout > 0)) throw gtamp::InputError("bench", "--timeout", "must be positive");
  const fs::path out(a.out);
  const std::string base = out.filename().empty() ? "bench" : out.filename().string();
  fs::create_directories(out / "instances");
  // Instances: named families are generated into <out>/instances/, files are used as given.
  std::vector<std::pair<std::string, std::string>> instances;
  for (const auto& f : a.families) {
    const std::string file = (out / "instances" / (f + ".json")).string();
    gtamp::instances::write_checked(
        gtamp::instances::generate_family(f, a.instance_seed, gtamp::instances::relative_urdf_dir(a.robots_dir, file),
                                          a.robots_dir),
        file);
    instances.emplace_back(f, file);
  }
  // A file is named by its stem, with as many parent folders (joined by '-') as it takes to
  // tell files of one stem apart (examples-roof_bolting_1, real-roof_bolting_1), and from the
  // families (generated-bo8 beside --family bo8).
  for (const auto& p : a.problems) {
    auto name_of = [](const fs::path& path, int parents) {
      std::string name = path.stem().string();
      fs::path dir = path.parent_path();
      for (int k = 0; k < parents && !dir.filename().empty(); ++k, dir = dir.parent_path())
        name = dir.filename().string() + "-" + name;
      return name;
    };
    int parents = 0;
    auto clashes = [&](int depth) {
      if (std::find(a.families.begin(), a.families.end(), name_of(fs::path(p), depth)) != a.families.end()) return true;
      for (const auto& q : a.problems)
        if (q != p && name_of(fs::path(q), depth) == name_of(fs::path(p), depth)) return true;
      return false;
    };
    while (parents < 8 && clashes(parents)) ++parents;
    instances.emplace_back(name_of(fs::path(p), parents), p);
  }
  std::vector<gtamp::bench::TrialSpec> trials;
  // The planners take turns, seed by seed: trials run side by side on the same machine load
  // (all of one planner's trials first let the first planner meet a cold cache or a busier
  // neighbour alone).
  for (const auto& [name, file] : instances)
    for (int t = 0; t < a.trials; ++t)
      for (const auto& planner : a.planners)
        trials.push_back({name, file, planner, t, a.trial_seed + static_cast<std::uint64_t>(t)});
  gtamp::bench::RunOptions options;
  options.worker_exe = fs::read_symlink("/proc/self/exe").string();
  options.work_dir = (out / "trials").string();
  options.timeout_s = a.timeout;
  options.grace_s = a.grace;
  options.jobs = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.anytime = a.anytime;
  options.verbose = !a.quiet;
  std::fprintf(stderr, "bench: %zu trials, %d at once, timeout %g s, results in %s\n", trials.size(), options.jobs,
               a.timeout, out.string().c_str());
  const auto results = gtamp::bench::run_trials(trials, options);
  const auto rows = gtamp::bench::summarize(results);
  write_text(out / (base + ".json"), gtamp::bench::report_json(rows, results, a.command, options));
  const std::string md = gtamp::bench::report_markdown(rows, a.command, options);
  write_text(out / (base + ".md"), md);
  write_text(out / (base + ".svg"), gtamp::bench::report_svg(rows, results, options));
  std::fputs(md.c_str(), stdout);
  std::printf("\nwrote %s.{json,md,svg}\n", (out / base).string().c_str());
  return gtamp::cli::kOk;
}

int run_bench_trial(const BenchArgs& a) {
  const auto r = gtamp::bench::run_trial(a.trial, a.timeout, a.anytime);
  const std::string tmp = a.result + ".part";
  write_text(tmp, gtamp::bench::trial_to_json(r));
  fs::rename(tmp, a.result);  // the parent never reads half a file
  return r.success ? gtamp::cli::kOk : gtamp::cli::kRejected;
}

}  // namespace

void gtamp::cli::add_bench_commands(CLI::App& app, gtamp::cli::CommandTable& commands) {
  auto a = std::make_shared<BenchArgs>();
  auto* bench = app.add_subcommand("bench", "Run the paper's benchmarks (Tables 1 and 2) with a timeout per trial");
  bench->add_option("--family", a->families, "generated instances: pa5 pa7 pa10 bo8 t2_r2 .. t2_r6")->delimiter(',');
  bench->add_option("--problem", a->problems, "problem files to run as they are")->delimiter(',');
  bench->add_option("--planner", a->planners, "ours, ap1, ap2 (a list)")->delimiter(',')->capture_default_str();
  bench->add_option("--trials", a->trials, "trials per instance and planner (planner seeds trial-seed + i)")
      ->capture_default_str();
  bench->add_option("--timeout", a->timeout, "s per trial, predicates included")->capture_default_str();
  bench->add_option("--grace", a->grace, "s after the timeout before a child is killed")->capture_default_str();
  bench->add_option("--jobs", a->jobs, "trials at once (default: the core count)");
  bench->add_option("--instance-seed", a->instance_seed, "seed of the generated instances")->capture_default_str();
  bench->add_option("--trial-seed", a->trial_seed, "planner seed of trial 0")->capture_default_str();
  bench->add_flag("--anytime", a->anytime, "run each trial to the timeout and report the best plan");
  bench->add_flag("-q,--quiet", a->quiet, "no line per finished trial");
  bench->add_option("--out", a->out, "output folder; files <out>/<name>.{json,md,svg}")->capture_default_str();
  bench->add_option("--robots-dir", a->robots_dir, "folder holding the URDFs")->capture_default_str();

  auto* worker = app.add_subcommand("bench-trial", "");  // hidden: one trial, run by `gtamp bench`
  worker->group("");
  worker->add_option("--problem", a->trial.problem)->required();
  worker->add_option("--instance", a->trial.instance)->required();
  worker->add_option("--planner", a->trial.planner)->required();
  worker->add_option("--trial", a->trial.trial)->required();
  worker->add_option("--seed", a->trial.seed)->required();
  worker->add_option("--timeout", a->timeout)->required();
  worker->add_option("--result", a->result)->required();
  worker->add_flag("--anytime", a->anytime);

  commands.add(bench, [a] {
    a->command = command_line();
    return run_bench(*a);
  });
  commands.add(worker, [a] { return run_bench_trial(*a); });
}
