#include <micro/base/exceptions.h>
#include <micro/output/rve_pictures.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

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
