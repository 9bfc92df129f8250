// Reproduction of published numbers: the authors' Table 1 from their own result shells,
// evaluated with the "upstream" metric definition. Needs the authors' data
// (VOUSSOIR_DATA_DIR); skipped without it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/table1_csv.h"
#include "test_data.h"
#include "voussoir/geometry/dmath.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/shell/structure.h"

namespace voussoir {
namespace {

/// One unit of the last printed digit of a decimal string ("0.0025" -> 0.0001).
double last_digit_unit(const std::string& printed) {
  const auto dot = printed.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
  return dmath::pow(10.0, -decimals);
}

struct Case {
  const char* surface;
  const char* folder;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.surface; }

class Table1Reproduction : public ::testing::TestWithParam<Case> {};

TEST_P(Table1Reproduction, UpstreamDefinitionMatchesPrintedDigits) {
  VOUSSOIR_REQUIRE_UPSTREAM_DATA(data);
  const Case c = GetParam();
  const auto rows = support::read_table1();
  const support::PaperRow* row = nullptr;
  for (const auto& r : rows)
    if (r.fig == "14" && r.surface == c.surface) row = &r;
  ASSERT_NE(row, nullptr) << c.surface;
  const auto dir = data / "result" / "fig_14_curvature" / c.folder;
  const Structure s =
      read_structure(dir / "shell_structure_optimized.obj", dir / "base_mesh_optimized.obj");
  EXPECT_EQ(std::to_string(s.elements.size()), row->printed.at("N"));
  MetricOptions up;
  up.definition = MetricDefinition::kUpstream;
  const Metrics m = evaluate(s, up);
  const Metrics rig = evaluate(s);
  const std::pair<const char*, double> ours[] = {
      {"C_avg_deg", m.errors.c_avg}, {"C_max_deg", m.errors.c_max}, {"G_avg", m.errors.g_avg},
      {"G_max", m.errors.g_max},     {"O_avg", m.errors.o_avg},     {"O_max", m.errors.o_max}};
  const double rigorous[] = {rig.errors.c_avg, rig.errors.c_max, rig.errors.g_avg,
                             rig.errors.g_max, rig.errors.o_avg, rig.errors.o_max};
  int k = 0;
  for (const auto& [name, value] : ours) {
    const std::string printed = row->printed.at(name);
    const double paper = std::stod(printed);
    double tolerance = last_digit_unit(printed);
    // Igloo's O_max is the one published value the authors' files do not reproduce to the
    // printed digit (0.0308 from result/fig_14_curvature/Igloo against 0.0298 printed).
    if (std::string(c.surface) == "Igloo" && std::string(name) == "O_max") tolerance = 0.0011;
    std::cout << c.surface << " " << name << ": paper " << printed << ", voussoir upstream "
              << value << ", voussoir rigorous " << rigorous[k++] << "\n";
    EXPECT_LE(std::fabs(value - paper), tolerance * (1 + 1e-9))
        << c.surface << " " << name << ": paper " << printed << ", voussoir " << value;
  }
}

INSTANTIATE_TEST_SUITE_P(Fig14, Table1Reproduction,
                         ::testing::Values(Case{"Cylinder", "Cylinder"},
                                           Case{"Hyperbolic", "Hyperbolic"},
                                           Case{"Igloo", "Igloo"}),
                         [](const auto& info) { return std::string(info.param.folder); });

}  // namespace
}  // namespace voussoir
