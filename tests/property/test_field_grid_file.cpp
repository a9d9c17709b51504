#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "property/field_grid_file.h"
#include "property/field_plot.h"

using namespace tether::property;
namespace fs = std::filesystem;

TEST_CASE("a field grid survives its files to 16-bit steps", "[property][grid]") {
  std::vector<FieldSample> samples;
  for (int i = 0; i < 5; ++i) {
    FieldSample s;
    s.position = {0.3 * i, 0.2 * i};
    s.value = 1.0 + 0.5 * i;
    s.sigma = 0.05;
    samples.push_back(s);
  }
  const GpField gp = GpField::fit(samples);
  FieldGrid g = predictGrid(gp, {-0.2, -0.3}, {1.4, 1.0}, 0.1);
  g.property = "temperature_c";
  g.units = "degC";
  CHECK(g.width() == 16);
  CHECK(g.height() == 13);
  int ix = 0, iy = 0;
  REQUIRE(g.cellAt({0.95, 0.65}, ix, iy));
  CHECK(ix == 11);
  CHECK(iy == 9);
  CHECK_FALSE(g.cellAt({1.5, 0.0}, ix, iy));
  const fs::path dir = fs::temp_directory_path() / "tether_test_field_grid";
  fs::remove_all(dir);
  const std::string yaml = saveFieldGrid(g, dir.string(), "t");
  const FieldGrid back = loadFieldGrid(yaml);
  CHECK(back.property == "temperature_c");
  CHECK(back.units == "degC");
  CHECK(back.resolution == Approx(0.1));
  CHECK((back.origin - g.origin).norm() < 1e-12);
  REQUIRE(back.width() == g.width());
  REQUIRE(back.height() == g.height());
  const double span = g.mean.maxCoeff() - g.mean.minCoeff();
  CHECK((back.mean - g.mean).cwiseAbs().maxCoeff() <= 0.5 * span / 65535 + 1e-12);
  CHECK((back.sd - g.sd).cwiseAbs().maxCoeff() <=
        0.5 * (g.sd.maxCoeff() - g.sd.minCoeff()) / 65535 + 1e-12);
  const cv::Mat plot = fieldPlot(g, samples);
  CHECK(plot.cols == 2 * 16 * 4 + 10);
  // A broken header names the file and the key.
  std::ofstream(dir / "bad.yaml") << "format: tether_field_grid 2\n";
  try {
    loadFieldGrid((dir / "bad.yaml").string());
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    CHECK(msg.find("bad.yaml") != std::string::npos);
    CHECK(msg.find("format") != std::string::npos);
  }
  fs::remove_all(dir);
}
