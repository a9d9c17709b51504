// tether-bench SUITE [--quick] [--seed N] [--world W] [--profile P] [ARGS...]: speed and
// accuracy figures as exactly one JSON object on stdout (with the sensor profile they were
// measured with). tether-bench --list names the suites.
#include <CLI/CLI.hpp>
#include <chrono>
#include <fstream>
#include <iostream>

#include "bench/suite_registry.h"

namespace tether::bench {

std::map<std::string, Suite>& suites() {
  static std::map<std::string, Suite> s;
  return s;
}

bool registerSuite(const std::string& name, const std::string& description, SuiteFn fn) {
  suites()[name] = Suite{description, std::move(fn)};
  return true;
}

sim::World loadBenchWorld(const std::string& name, const BenchOptions& opt) {
  sim::World w = sim::loadWorld(name);
  sim::applySensorProfile(w, opt.profile);
  sim::switchOffErrorSources(w, opt.sensors_off);
  return w;
}

}  // namespace tether::bench

int main(int argc, char** argv) {
  using namespace tether::bench;
  CLI::App app{"tether-bench: speed and accuracy figures of tether as one JSON object on stdout"};
  std::string suite;
  bool list = false;
  BenchOptions opt;
  app.add_flag("--list", list, "List the suites and exit");
  app.add_option("suite", suite, "Suite to run (see --list)");
  app.add_option("args", opt.args, "Suite arguments (e.g. log files or a dataset directory)");
  app.add_flag("--quick", opt.quick, "Fewer repetitions: a smoke run, figures less precise");
  app.add_option("--seed", opt.seed, "Random seed (reported in the output)");
  app.add_option("--world", opt.world, "World for suites that run the simulator");
  std::string profile = "realistic";
  app.add_option("--profile", profile,
                 "Sensor profile of the simulator: realistic (real devices' error sources) or "
                 "ideal (exact geometry)")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  app.add_option("--sensor-off", opt.sensors_off,
                 "Switch these error sources off on top of the profile (comma separated; "
                 "simulator-world suites)")
      ->delimiter(',');
  app.add_option("--seconds", opt.seconds,
                 "Seconds each part of a timed suite runs (fuzz: per harness, default 60)")
      ->check(CLI::PositiveNumber);
  std::string markdown_file;
  app.add_option("--markdown", markdown_file,
                 "Also write the suite's Markdown table (suites that make one, e.g. "
                 "laser_realism) to this file");
  CLI11_PARSE(app, argc, argv);
  opt.profile = tether::sim::sensorProfileFromName(profile);

  if (list || suite.empty()) {
    for (const auto& [name, s] : suites()) std::cout << name << "\t" << s.description << "\n";
    return list ? 0 : 1;
  }
  const auto it = suites().find(suite);
  if (it == suites().end()) {
    std::cerr << "tether-bench: unknown suite '" << suite << "' (tether-bench --list names them)\n";
    return 2;
  }
  try {
    const auto t0 = std::chrono::steady_clock::now();
    nlohmann::json out = it->second.run(opt);
    out["suite"] = suite;
    out["seed"] = opt.seed;
    if (!out.contains("profile")) out["profile"] = profile;  // a suite may fix its own
    if (!opt.sensors_off.empty()) out["sensors_off"] = opt.sensors_off;
    out["quick"] = opt.quick;
    out["bench_wall_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!markdown_file.empty()) {
      if (!out.contains("markdown")) throw std::runtime_error("this suite makes no Markdown table");
      std::ofstream md(markdown_file);
      md << out["markdown"].get<std::string>();
      if (!md) throw std::runtime_error("cannot write '" + markdown_file + "'");
    }
    std::cout << out.dump(2) << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "tether-bench " << suite << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
