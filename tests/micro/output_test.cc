#include <micro/base/exceptions.h>
#include <micro/output/curve_plot.h>
#include <micro/output/rve_pictures.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "lattices.h"

using namespace hottear::micro;
using namespace hottear::micro::testing;

namespace
{
  std::string
  read(const std::string &path)
  {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  unsigned
  count(const std::string &text, const std::string &what)
  {
    unsigned n     = 0;
    std::size_t at = 0;
    while ((at = text.find(what, at)) != std::string::npos)
      ++n, at += what.size();
    return n;
  }

  bool
  exists(const std::string &path)
  {
    return std::ifstream(path).good();
  }
} // namespace

TEST(Output, SvgDrawsEveryGrainAndTheCaption)
{
  RandomNucleiParameters p;
  p.n_grains             = 50;
  const auto topology    = tessellate(generate_random_nuclei(p), BoundaryKind::box);
  const auto state       = uniform_solid_state(topology, 0.9);
  const std::string path = ::testing::TempDir() + "rve.svg";
  write_svg(topology, state, path);
  const auto text = read(path);
  // One cell outline and one solid polygon per grain.
  EXPECT_EQ(count(text, "<polygon"), 2u * 50);
  EXPECT_NE(text.find("50 grains, box, g_s = 0.9,"), std::string::npos);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
  EXPECT_FALSE(exists(path + ".partial"));
}

TEST(Output, VtuHasOneCellPerGrainAndChannel)
{
  RandomNucleiParameters p;
  p.n_grains             = 30;
  const auto topology    = tessellate(generate_random_nuclei(p), BoundaryKind::periodic);
  const auto state       = uniform_solid_state(topology, 0.95);
  const std::string path = ::testing::TempDir() + "rve.vtu";
  write_vtu(topology, state, path);
  const auto text      = read(path);
  std::size_t n_points = topology.n_vertices();
  for (const auto &g : topology.grains)
    n_points += g.corners.size();
  EXPECT_NE(text.find("NumberOfPoints=\"" + std::to_string(n_points) + "\" NumberOfCells=\"" +
                      std::to_string(30 + topology.n_channels()) + "\""),
            std::string::npos);
  EXPECT_NE(text.find("Name=\"half_width_m\""), std::string::npos);
  EXPECT_NE(text.find("</VTKFile>"), std::string::npos);
}

TEST(Output, UnwritableDirectoryLeavesNoFile)
{
  Nuclei nuclei;
  nuclei.box          = Box{ 1e-4, 1e-4 };
  nuclei.positions    = { Point(0.5e-4, 0.5e-4) };
  nuclei.orientations = { 0 };
  const auto topology = tessellate(nuclei, BoundaryKind::box);
  const auto state    = uniform_solid_state(topology, 0.9);
  EXPECT_EQ(message_of<InputError>([&] { write_svg(topology, state, "/nonexistent/dir/rve.svg"); }),
            "Output file '/nonexistent/dir/rve.svg' cannot be written (is the directory there and "
            "writable?).");
}

TEST(Output, CurvePlotDrawsEveryPointInsideThePlotArea)
{
  PlotCurve c;
  c.label = "stress";
  for (int k = 0; k <= 40; ++k)
  {
    c.x.push_back(0.1 * k);
    c.y.push_back(0.5 * k * k);
  }
  const std::string file = ::testing::TempDir() + "curve.svg";
  write_curve_svg({ c, PlotCurve() }, "strain (%)", "stress (Pa)", "Tension", file);
  const std::string svg = read(file);
  EXPECT_EQ(count(svg, "<polyline"), 1u) << "the empty curve is skipped";
  const std::size_t begin = svg.find("points=\"") + 8;
  std::istringstream points(svg.substr(begin, svg.find('"', begin) - begin));
  unsigned n = 0;
  std::string pair;
  while (points >> pair)
  {
    const double x = std::stod(pair.substr(0, pair.find(','))), y = std::stod(pair.substr(pair.find(',') + 1));
    EXPECT_GE(x, 90 - 1e-9);
    EXPECT_LE(x, 620 + 1e-9);
    EXPECT_GE(y, 40 - 1e-9);
    EXPECT_LE(y, 360 + 1e-9);
    ++n;
  }
  EXPECT_EQ(n, 41u);
  EXPECT_NE(svg.find(">strain (%)<"), std::string::npos);
  EXPECT_FALSE(exists(file + ".partial"));
}

TEST(Output, SvgShadesClustersAndGreysSingleGrains)
{
  const Topology t = tessellate(square_lattice(4, 100e-6, false), BoundaryKind::box);
  const SolidState s = uniform_solid_state(t, 0.9);
  SvgOptions options;
  options.bridged.assign(t.n_channels(), 0);
  options.bridged[0] = options.bridged[1] = 1; // two bridges: one cluster of 2 or 3 grains
  std::vector<unsigned> touched;
  for (const unsigned c : { 0u, 1u })
    for (const unsigned g : t.channels[c].grains)
      if (std::find(touched.begin(), touched.end(), g) == touched.end())
        touched.push_back(g);
  const std::string file = ::testing::TempDir() + "clusters.svg";
  write_svg(t, s, file, options);
  const std::string svg = read(file);
  EXPECT_EQ(count(svg, "fill=\"rgb(215,215,215)\""), 16 - touched.size()) << "single grains are grey";
  EXPECT_NE(svg.find(std::to_string(16 - touched.size() + 1) + " clusters (largest " + std::to_string(touched.size()) + ")"),
            std::string::npos);
}

TEST(Output, CurvePlotLogAxisAndSeveralSeries)
{
  PlotCurve ideal, none;
  ideal.label = "ideal feeding";
  none.label  = "no feeding";
  none.colour = "#c0392b";
  none.dash   = "6,4";
  for (int k = 0; k <= 10; ++k)
  {
    ideal.x.push_back(k);
    ideal.y.push_back(0.05 + 0.05 * k);
    none.x.push_back(k);
    none.y.push_back(0.05 * std::pow(10., k)); // 0.05 .. 5e8: ten decades
  }
  none.y[3] = -1; // not drawable on a log axis: left out
  EXPECT_TRUE(spans_decades({ ideal, none }));
  EXPECT_FALSE(spans_decades({ ideal }));
  PlotOptions options;
  options.log_y          = true;
  const std::string file = ::testing::TempDir() + "log.svg";
  write_curve_svg({ ideal, none }, "strain (%)", "stress (Pa)", "Tension", file, options);
  const std::string svg = read(file);
  EXPECT_EQ(count(svg, "<polyline"), 2u);
  EXPECT_EQ(count(svg, "stroke-dasharray=\"6,4\""), 2u) << "the dashed curve and its legend line";
  EXPECT_NE(svg.find(">ideal feeding<"), std::string::npos);
  EXPECT_NE(svg.find(">no feeding<"), std::string::npos);
  EXPECT_NE(svg.find("stress (Pa) (log scale)"), std::string::npos);
  // Decades from 0.01 to 1e9: equal spacing per decade, the first point of
  // the steep curve (0.05) 1.3 decades above the bottom.
  const std::size_t second = svg.find("<polyline", svg.find("<polyline") + 1);
  const std::size_t begin  = svg.find("points=\"", second) + 8;
  std::istringstream points(svg.substr(begin, svg.find('"', begin) - begin));
  std::vector<double> y;
  for (std::string pair; points >> pair;)
    y.push_back(std::stod(pair.substr(pair.find(',') + 1)));
  ASSERT_EQ(y.size(), 10u) << "the negative value is left out";
  const double per_decade = 320. / 11;
  EXPECT_NEAR(y[0], 40 + 320 - (std::log10(0.05) + 2) * per_decade, 0.05);
  EXPECT_NEAR(y[1] - y[2], per_decade, 0.05);
}
