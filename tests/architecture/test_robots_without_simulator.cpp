// No robot process knows the simulator: the programs a real robot runs hold no code of sim/,
// and no source they are built from includes a header of sim/. (tether-sim itself is checked
// too, so that the symbol test cannot pass because nm found nothing at all.)
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

// The text of every .h and .cpp under root/folder, by path.
std::vector<std::pair<fs::path, std::string>> sources(const char* folder) {
  std::vector<std::pair<fs::path, std::string>> out;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(TETHER_SOURCE_DIR) / folder)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".h" && ext != ".cpp") continue;
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    out.emplace_back(e.path(), ss.str());
  }
  return out;
}

// The demangled symbols of a program that lie in namespace tether::sim.
int simSymbols(const std::string& program) {
  const std::string path = std::string(TETHER_BINARY_DIR) + "/bin/" + program;
  REQUIRE(fs::exists(path));
  const std::string cmd = "nm -C '" + path + "' 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  REQUIRE(pipe);
  char line[4096];
  int n = 0, lines = 0;
  while (std::fgets(line, sizeof line, pipe.get())) {
    ++lines;
    n += std::string(line).find("tether::sim::") != std::string::npos;
  }
  INFO(program << ": " << lines << " symbols");
  REQUIRE(lines > 100);  // nm read the program
  return n;
}

}  // namespace

TEST_CASE("the robot programs link nothing of the simulator", "[architecture]") {
  for (const char* p : {"tether-base", "tether-explorer", "tether-localize", "tether-learn",
                        "tether-map-features"}) {
    INFO(p);
    CHECK(simSymbols(p) == 0);
  }
  CHECK(simSymbols("tether-sim") > 0);
}

TEST_CASE("the robots' sources and libraries include nothing of the simulator", "[architecture]") {
  const fs::path root = TETHER_SOURCE_DIR;
  int files = 0;
  for (const char* folder :
       {"common", "occupancy", "tracker", "planner", "fusion", "landmarks", "learning",
        "localization", "features", "base_robot", "explorer_robot"}) {
    for (const auto& e : fs::recursive_directory_iterator(root / folder)) {
      const std::string ext = e.path().extension().string();
      if (ext != ".h" && ext != ".cpp") continue;
      const std::string name = e.path().filename().string();
      // Tools for the simulator that live beside the module they serve.
      if (name == "world_floor_map.h" || name == "world_floor_map.cpp" || name == "plan_main.cpp" ||
          name == "calibrate_helix_main.cpp") {
        continue;
      }
      ++files;
      std::ifstream in(e.path());
      std::stringstream ss;
      ss << in.rdbuf();
      INFO(e.path().string());
      CHECK(ss.str().find("#include \"sim/") == std::string::npos);
    }
  }
  CHECK(files > 100);
}

TEST_CASE(
    "the map model knows nothing of learning or localization, localization nothing of learning",
    "[architecture]") {
  const std::vector<std::pair<const char*, std::vector<const char*>>> rules = {
      {"landmarks", {"#include \"learning/", "#include \"localization/"}},
      {"localization", {"#include \"learning/"}}};
  for (const auto& [folder, forbidden] : rules) {
    const auto files = sources(folder);
    CHECK(files.size() > 10);
    for (const auto& [path, text] : files) {
      INFO(path.string());
      for (const char* f : forbidden) CHECK(text.find(f) == std::string::npos);
    }
  }
}
