// Step pictures of a loaded RVE (spec section 7): flow lines, force colours,
// pores, VTU/PVD files, and the tension test's observer that feeds them.

#include <micro/mechanics/load_cases.h>
#include <micro/output/step_pictures.h>
#include <micro/output/step_vtu.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>

#include "lattices.h"

using namespace hottear::micro;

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

  /** Every element that starts with @p head (e.g. "<line class=\"flow\""), in file order. */
  std::vector<std::string>
  elements(const std::string &text, const std::string &head)
  {
    std::vector<std::string> found;
    for (std::size_t at = text.find(head); at != std::string::npos; at = text.find(head, at + 1))
      found.push_back(text.substr(at, text.find('>', at) - at + 1));
    return found;
  }

  double
  attribute(const std::string &element, const std::string &name)
  {
    const std::size_t at = element.find(" " + name + "=\"");
    EXPECT_NE(at, std::string::npos) << name << " in " << element;
    return std::stod(element.substr(at + name.size() + 3));
  }

  std::string
  text_attribute(const std::string &element, const std::string &name)
  {
    const std::size_t at    = element.find(" " + name + "=\"");
    const std::size_t begin = at + name.size() + 3;
    return element.substr(begin, element.find('"', begin) - begin);
  }

  /**
   * A small XML well-formedness check for the files written here (no
   * comments, CDATA or entities): every tag closes in order, one root.
   */
  bool
  well_formed(const std::string &xml, std::string &problem)
  {
    std::vector<std::string> open;
    unsigned n_roots = 0;
    std::size_t at   = 0;
    while ((at = xml.find('<', at)) != std::string::npos)
    {
      const std::size_t end = xml.find('>', at);
      if (end == std::string::npos)
        return problem = "unterminated tag", false;
      const std::string tag = xml.substr(at + 1, end - at - 1);
      at                    = end;
      if (tag.empty() || tag[0] == '?')
        continue;
      if (tag[0] == '/')
      {
        if (open.empty() || open.back() != tag.substr(1))
          return problem =
                     "</" + tag.substr(1) + "> closes " + (open.empty() ? "nothing" : open.back()),
                 false;
        open.pop_back();
        continue;
      }
      if (std::count(tag.begin(), tag.end(), '"') % 2 != 0)
        return problem = "odd quotes in <" + tag + ">", false;
      if (open.empty())
        ++n_roots;
      if (tag.back() != '/')
        open.push_back(tag.substr(0, tag.find_first_of(" \n")));
    }
    if (!open.empty())
      return problem = "<" + open.back() + "> never closed", false;
    if (n_roots != 1)
      return problem = std::to_string(n_roots) + " root elements", false;
    return true;
  }

  /** Number of whitespace-separated values in the DataArray named @p name inside @p section
   * ("CellData"...). */
  std::size_t
  n_values(const std::string &xml, const std::string &section, const std::string &name)
  {
    const std::size_t s = xml.find("<" + section + ">");
    if (s == std::string::npos)
      return 0;
    const std::size_t e = xml.find("</" + section + ">", s);
    const std::size_t a = xml.find("Name=\"" + name + "\"", s);
    if (a == std::string::npos || a > e)
      return 0;
    const std::size_t begin = xml.find('>', a) + 1;
    std::istringstream values(xml.substr(begin, xml.find("</DataArray>", begin) - begin));
    std::size_t n = 0;
    std::string v;
    while (values >> v)
      ++n;
    return n;
  }

  /** A state and solution of the right sizes, at rest, every film liquid. */
  struct HandSolution
  {
    NetworkState state;
    NetworkSolution solution;
    std::vector<char> pore;
    SolidState solid;

    explicit HandSolution(const Topology &t)
        : state(reference_state(t)), solid(uniform_solid_state(t, 0.9))
    {
      solution.grain_velocity.assign(t.n_grains(), Point::Zero());
      solution.vertex_pressure.assign(t.n_vertices(), 0);
      solution.vertex_is_liquid.assign(t.n_vertices(), 1);
      solution.channel_flux.assign(t.n_channels(), { 0, 0 });
      solution.channel_force.assign(t.n_channels(), { Point::Zero(), Point::Zero() });
      solution.channel_half_width.assign(t.n_channels(), 1e-6);
      pore.assign(t.n_channels(), 0);
    }

    StepView
    view(const Topology &t) const
    {
      return { t, solid, state, solution, pore };
    }
  };

  /** Three grains in a row-ish box: two or three channels between them. */
  Topology
  three_grains()
  {
    Nuclei nuclei;
    nuclei.box          = Box{ 300e-6, 200e-6 };
    nuclei.positions    = { Point(50e-6, 60e-6), Point(150e-6, 140e-6), Point(250e-6, 70e-6) };
    nuclei.orientations = { 0.1, 0.5, 0.9 };
    return tessellate(nuclei, BoundaryKind::box);
  }
} // namespace

TEST(StepPictures, ForceColourFollowsTheSignOfTheNormalForce)
{
  const Topology t = three_grains();
  ASSERT_GE(t.n_channels(), 2u);
  HandSolution s(t);
  // Channel 0 in traction (the film pulls the grains together: grain a's
  // force on the liquid points from b to a), the others in compression,
  // with magnitudes 1, 2, 3 ... N/m.
  for (unsigned c = 0; c < t.n_channels(); ++c)
  {
    const Point n               = t.channels[c].normal;
    const double sign           = c == 0 ? -1 : 1;
    s.solution.channel_force[c] = { sign * (c + 1.) * n, -sign * (c + 1.) * n };
  }
  EXPECT_NEAR(channel_force(s.view(t), 0).normal, 1, 1e-12) << "traction is positive";
  EXPECT_NEAR(channel_force(s.view(t), 1).normal, -2, 1e-12);

  const std::string file = ::testing::TempDir() + "forces.svg";
  write_step_svg(s.view(t), file);
  const std::string svg  = read(file);
  const auto traction    = elements(svg, "<line class=\"force traction\"");
  const auto compression = elements(svg, "<line class=\"force compression\"");
  ASSERT_EQ(traction.size(), 1u);
  ASSERT_EQ(compression.size(), t.n_channels() - 1);
  EXPECT_EQ(text_attribute(traction[0], "stroke"), "rgb(215,25,28)") << "traction is red";
  for (const auto &line : compression)
    EXPECT_EQ(text_attribute(line, "stroke"), "rgb(30,70,215)") << "compression is blue";
  // Width proportional to |F|: the largest force gets the widest line (5 px).
  EXPECT_NEAR(attribute(traction[0], "stroke-width"), 5. / t.n_channels(), 1e-3);
  EXPECT_NEAR(attribute(compression.back(), "stroke-width"), 5., 1e-3);
  // The line joins the two nuclei (pixel coordinates: 800 px for 300 um, 10 px pad, 3 % margin).
  const double scale = 800 / 300e-6;
  const Channel &ch  = t.channels[0];
  const Point a = t.grains[ch.grains[0]].nucleus, b = t.grains[ch.grains[1]].nucleus;
  EXPECT_NEAR(attribute(traction[0], "x1"), 10 + (a.x() + 9e-6) * scale, 0.01);
  EXPECT_NEAR(attribute(traction[0], "x2"), 10 + (b.x() + 9e-6) * scale, 0.01);
}

TEST(StepPictures, OneFlowLinePerLiquidChannelWidthProportionalToFlux)
{
  const Topology t = hottear::micro::testing::random_box_rve(40, 5);
  HandSolution s(t);
  std::vector<double> q(t.n_channels());
  for (unsigned c = 0; c < t.n_channels(); ++c)
  {
    q[c]                       = 1e-12 * std::sin(1.7 * c + 0.3); // both signs, all magnitudes
    s.solution.channel_flux[c] = { q[c] + 3e-13, -q[c] + 3e-13 }; // plus a symmetric intake
  }
  s.state.bridged[3]     = 1; // a bridge and a pore carry no flow line
  s.pore[5]              = 1;
  const std::string file = ::testing::TempDir() + "flow.svg";
  write_step_svg(s.view(t), file);
  const std::string svg = read(file);
  const auto lines      = elements(svg, "<line class=\"flow\"");
  ASSERT_EQ(lines.size(), t.n_channels() - 2);
  double q_max = 0;
  for (unsigned c = 0; c < t.n_channels(); ++c)
    if (c != 3 && c != 5)
      q_max = std::max(q_max, std::abs(q[c]));
  std::vector<std::pair<double, double>> flux_width;
  for (unsigned c = 0, k = 0; c < t.n_channels(); ++c)
  {
    if (c == 3 || c == 5)
      continue;
    EXPECT_NEAR(channel_flow(s.view(t), c), q[c], 1e-25);
    const double w = attribute(lines[k++], "stroke-width");
    EXPECT_NEAR(w, 5 * std::abs(q[c]) / q_max, 1e-3) << "channel " << c;
    flux_width.emplace_back(std::abs(q[c]), w);
  }
  std::sort(flux_width.begin(), flux_width.end());
  for (std::size_t k = 1; k < flux_width.size(); ++k)
    EXPECT_LE(flux_width[k - 1].second, flux_width[k].second) << "width monotone in |flux|";
  EXPECT_EQ(elements(svg, "<g class=\"pore\"").size(), 1u) << "the pore is drawn empty";
  EXPECT_GT(elements(svg, "<polygon class=\"flow-dir\"").size(), 0u) << "direction triangles";
  EXPECT_EQ(elements(svg, "<rect class=\"initial\"").size(), 1u) << "the initial outline";
  EXPECT_NE(text_attribute(elements(svg, "<rect class=\"initial\"")[0], "stroke-dasharray"), "");
}

TEST(StepPictures, FlowTriangleAndVelocityArrowPointTheRightWay)
{
  const Topology t = three_grains();
  HandSolution s(t);
  // Flow from vertex j to i on channel 0; grain 2 moves in +x.
  s.solution.channel_flux[0]   = { -1e-12, 1e-12 };
  s.solution.grain_velocity[2] = Point(5e-6, 0);
  const std::string file       = ::testing::TempDir() + "directions.svg";
  write_step_svg(s.view(t), file);
  const std::string svg = read(file);
  const auto triangles  = elements(svg, "<polygon class=\"flow-dir\"");
  ASSERT_EQ(triangles.size(), 1u);
  std::istringstream corners(text_attribute(triangles[0], "points"));
  std::vector<Point> p;
  for (std::string pair; corners >> pair;)
    p.emplace_back(std::stod(pair.substr(0, pair.find(','))),
                   std::stod(pair.substr(pair.find(',') + 1)));
  ASSERT_EQ(p.size(), 3u);
  // The tip is the first corner: it lies towards vertex i (pixel y points down).
  const Channel &ch   = t.channels[0];
  const Point towards = ch.end_points[0] - ch.end_points[1];
  const Point tip     = p[0] - 0.5 * (p[1] + p[2]);
  EXPECT_GT(tip.x() * towards.x() - tip.y() * towards.y(), 0);
  const auto arrows = elements(svg, "<g class=\"velocity\"");
  ASSERT_EQ(arrows.size(), 1u) << "grains at rest get no arrow";
}

TEST(StepPictures, VtuFilesAreWellFormedWithEveryField)
{
  const Topology t = hottear::micro::testing::random_box_rve(30, 2);
  HandSolution s(t);
  s.pore[1]          = 1;
  s.state.bridged[2] = 1;
  for (unsigned g = 0; g < t.n_grains(); ++g)
    s.state.displacement[g] = Point(1e-6 * g, 0);
  const std::string grains   = ::testing::TempDir() + "grains.vtu",
                    channels = ::testing::TempDir() + "channels.vtu";
  write_step_grains_vtu(s.view(t), grains);
  write_step_channels_vtu(s.view(t), channels);

  std::string problem;
  const std::string g = read(grains);
  ASSERT_TRUE(well_formed(g, problem)) << problem;
  std::size_t n_points = 0;
  for (unsigned k = 0; k < t.n_grains(); ++k)
    n_points += solid_polygon(t, s.solid, k).size();
  EXPECT_NE(g.find("NumberOfPoints=\"" + std::to_string(n_points) + "\" NumberOfCells=\"30\""),
            std::string::npos);
  for (const char *name : { "grain_id", "cluster_id", "cluster_size", "orientation_rad" })
    EXPECT_EQ(n_values(g, "CellData", name), 30u) << name;
  for (const char *name : { "velocity_m_per_s", "displacement_m" })
    EXPECT_EQ(n_values(g, "CellData", name), 90u) << name;

  const std::string c = read(channels);
  ASSERT_TRUE(well_formed(c, problem)) << problem;
  const std::size_t n = t.n_channels();
  EXPECT_NE(c.find("NumberOfPoints=\"" + std::to_string(2 * n) + "\" NumberOfCells=\"" +
                   std::to_string(n) + "\""),
            std::string::npos);
  for (const char *name : { "channel_id",
                            "grain_a",
                            "grain_b",
                            "flux_m2_per_s",
                            "normal_force_N_per_m",
                            "half_width_m",
                            "pressure_Pa",
                            "pore",
                            "bridged" })
    EXPECT_EQ(n_values(c, "CellData", name), n) << name;
  for (const char *name : { "flow_m2_per_s", "force_N_per_m" })
    EXPECT_EQ(n_values(c, "CellData", name), 3 * n) << name;
  EXPECT_EQ(n_values(c, "PointData", "pressure_Pa"), 2 * n);
  EXPECT_EQ(n_values(c, "Cells", "connectivity"), 2 * n);
  EXPECT_EQ(n_values(c, "Cells", "types"), n);

  // A broken file is caught by the checker (it can fail).
  EXPECT_FALSE(well_formed(c.substr(0, c.size() / 2), problem));
}

TEST(StepPictures, MismatchedSizesAreRefused)
{
  const Topology t = three_grains();
  HandSolution s(t);
  s.pore.assign(1, 0);
  EXPECT_THROW(write_step_svg(s.view(t), ::testing::TempDir() + "bad.svg"), std::invalid_argument);
}

// The observer sees the initial state and every accepted step; saving
// every 3rd step plus the last gives a PVD that lists each saved file.
TEST(StepPictures, TensionObserverFeedsAPvdSeries)
{
  const Topology t       = hottear::micro::testing::random_box_rve(50, 1);
  const SolidState solid = uniform_solid_state(t, 0.92);
  TensionParameters tension;
  tension.final_strain = 0.006;
  std::vector<unsigned> seen;
  std::vector<double> strains;
  PvdSeries series;
  const std::string dir = ::testing::TempDir();
  unsigned last_saved   = 0;
  std::vector<char> no_pores;
  tension.observer = [&](const TensionStep &step)
  {
    seen.push_back(step.step);
    strains.push_back(step.strain);
    EXPECT_EQ(step.record.n_steps, step.step);
    EXPECT_EQ(step.solution.grain_velocity.size(), t.n_grains());
    if (step.step % 3 != 0)
      return;
    const StepView view{ t, step.solid, step.state, step.solution, no_pores };
    const std::string name = "obs_" + std::to_string(step.step) + ".vtu";
    write_step_channels_vtu(view, dir + name);
    series.add(step.strain, { name });
    series.write(dir + "obs.pvd");
    last_saved = step.step;
  };
  const TensionResult r = run_tension_test(
      t, solid, MechanicsParameters(), tension, StepParameters(), reference_state(t));
  ASSERT_FALSE(r.ended_early) << r.end_reason;
  ASSERT_EQ(seen.size(), r.history.size());
  for (std::size_t k = 0; k < seen.size(); ++k)
  {
    EXPECT_EQ(seen[k], r.history[k].n_steps);
    EXPECT_DOUBLE_EQ(strains[k], r.history[k].strain);
  }
  EXPECT_EQ(seen.front(), 0u);
  EXPECT_EQ(seen.back(), r.n_steps);
  const std::string pvd = read(dir + "obs.pvd");
  std::string problem;
  ASSERT_TRUE(well_formed(pvd, problem)) << problem;
  EXPECT_EQ(count(pvd, "<DataSet "), last_saved / 3 + 1);
  for (unsigned k = 0; k <= last_saved; k += 3)
  {
    EXPECT_NE(pvd.find("file=\"obs_" + std::to_string(k) + ".vtu\""), std::string::npos) << k;
    EXPECT_TRUE(std::ifstream(dir + "obs_" + std::to_string(k) + ".vtu").good());
  }
}

// Pores on a solved step (hand-set: the cavitation model is not there yet):
// each is drawn empty and carries no flow line; the rest is untouched.
TEST(StepPictures, PoresOnASolvedStepAreDrawnEmpty)
{
  const Topology t       = hottear::micro::testing::random_box_rve(200, 1);
  const SolidState solid = uniform_solid_state(t, 0.92);
  TensionParameters tension;
  tension.final_strain = 0.01;
  std::optional<NetworkState> state;
  std::optional<NetworkSolution> solution;
  tension.observer = [&](const TensionStep &step)
  {
    state    = step.state;
    solution = step.solution;
  };
  run_tension_test(t, solid, MechanicsParameters(), tension, StepParameters(), reference_state(t));
  ASSERT_TRUE(state && solution);
  // The ten films of lowest mean pressure hold a pore.
  std::vector<std::pair<double, unsigned>> by_pressure;
  unsigned n_liquid = 0;
  for (unsigned c = 0; c < t.n_channels(); ++c)
    if (!state->bridged[c])
    {
      ++n_liquid;
      const Channel &ch = t.channels[c];
      by_pressure.emplace_back(
          solution->vertex_pressure[ch.vertices[0]] + solution->vertex_pressure[ch.vertices[1]], c);
    }
  std::sort(by_pressure.begin(), by_pressure.end());
  std::vector<char> pore(t.n_channels(), 0);
  for (unsigned k = 0; k < 10; ++k)
    pore[by_pressure[k].second] = 1;
  const StepView view{ t, solid, *state, *solution, pore };
  const std::string file = ::testing::TempDir() + "pores_200.svg";
  StepPictureOptions options;
  options.caption = "hand-set pores";
  write_step_svg(view, file, options);
  const std::string svg = read(file);
  std::string problem;
  ASSERT_TRUE(well_formed(svg, problem)) << problem;
  EXPECT_EQ(elements(svg, "<g class=\"pore\"").size(), 10u);
  EXPECT_EQ(elements(svg, "<line class=\"flow\"").size(), n_liquid - 10);
  EXPECT_EQ(elements(svg, "<line class=\"force ").size(), n_liquid)
      << "a pore still transmits its pressure";
  // An arrow for every grain whose arrow is at least half a pixel (0.8 spacings at the fastest).
  double v_max = 0;
  for (const Point &v : solution->grain_velocity)
    v_max = std::max(v_max, v.norm());
  const double arrow_px = 0.8 * 800 * std::sqrt(t.box.area() / 200) / t.box.width;
  unsigned n_arrows     = 0;
  for (const Point &v : solution->grain_velocity)
    n_arrows += v.norm() / v_max * arrow_px >= 0.5 ? 1 : 0;
  EXPECT_GT(n_arrows, 150u);
  EXPECT_EQ(elements(svg, "<g class=\"velocity\"").size(), n_arrows);
  EXPECT_NE(svg.find("10 pores"), std::string::npos);
  EXPECT_EQ(channel_flow(view, by_pressure[0].second), 0.);
}

TEST(StepPictures, InitialGrainOutlinesOnRequest)
{
  const Topology t = hottear::micro::testing::random_box_rve(30, 4);
  HandSolution s(t);
  for (unsigned g = 0; g < t.n_grains(); ++g)
    s.state.displacement[g] = Point(0.05 * t.grains[g].nucleus.x(), 0); // 5 % strain, affine
  StepPictureOptions options;
  const std::string file = ::testing::TempDir() + "initial.svg";
  write_step_svg(s.view(t), file, options);
  EXPECT_EQ(count(read(file), "class=\"initial-grains\""), 0u) << "off by default";
  options.draw_initial_grains = true;
  write_step_svg(s.view(t), file, options);
  const std::string svg   = read(file);
  const std::size_t begin = svg.find("<g class=\"initial-grains\"");
  ASSERT_NE(begin, std::string::npos);
  EXPECT_EQ(count(svg.substr(begin, svg.find("</g>", begin) - begin), "<polygon"), 30u);
  EXPECT_NE(elements(svg, "<g class=\"initial-grains\"")[0].find("stroke-dasharray"),
            std::string::npos);
}
