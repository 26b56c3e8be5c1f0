#include <micro/base/exceptions.h>
#include <micro/mechanics/load_cases.h>
#include <micro/mechanics/step_engine.h>
#include <micro/mechanics/tension_load.h>
#include <micro/tessellation/union_find.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace hottear::micro
{
  namespace
  {
    /** Is some vertex on side @p to reached from side @p from through liquid channels and films? */
    bool
    liquid_connects(const Topology &topology,
                    const std::vector<char> &bridged,
                    const Side from,
                    const Side to)
    {
      UnionFind sets(topology.n_vertices());
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (!bridged[c])
          sets.unite(topology.channels[c].vertices[0], topology.channels[c].vertices[1]);
      for (const BoundaryFace &f : topology.boundary_faces)
        if (f.height > 0)
          sets.unite(f.vertices[0], f.vertices[1]);
      std::vector<char> reached(topology.n_vertices(), 0);
      for (unsigned v = 0; v < topology.n_vertices(); ++v)
        if (topology.vertices[v].sides & side_bit(from))
          reached[sets.find(v)] = 1;
      for (unsigned v = 0; v < topology.n_vertices(); ++v)
        if ((topology.vertices[v].sides & side_bit(to)) && reached[sets.find(v)])
          return true;
      return false;
    }

  } // namespace

  TensionResult
  run_tension_test(const Topology &topology,
                   const SolidState &solid,
                   const MechanicsParameters &mechanics,
                   const TensionParameters &tension,
                   const StepParameters &steps,
                   const NetworkState &initial,
                   const std::function<void(const TensionRecord &)> &on_step,
                   RveSolidification *solidifying,
                   const double cooling_rate)
  {
    const auto start = std::chrono::steady_clock::now();
    if (topology.boundary != BoundaryKind::box)
      throw InputError("the tension test needs a box RVE (Microstructure/Boundary = box)");
    if (!(tension.strain_rate > 0) || !(tension.final_strain > 0))
      throw InputError("the tension test needs a positive strain rate and final strain");
    if (steps.control == StepControl::adaptive && steps.scheme != TimeScheme::heun)
      throw InputError("the adaptive step control estimates its error with Heun's scheme: "
                       "set the time scheme to heun");

    if (solidifying && !(cooling_rate < 0))
      throw InputError(
          "a tension test that solidifies during the load needs a cooling rate < 0 K/s");
    if (!(steps.closure_tolerance > 0 && steps.closure_tolerance < 1e-3))
      throw InputError("the closure tolerance must lie in (0, 1e-3)");

    const TensionLoad load(topology, mechanics, tension);
    EngineOptions options;
    options.cavitation   = tension.cavitation;
    options.coalescence  = tension.coalescence;
    options.solidifying  = solidifying;
    options.cooling_rate = cooling_rate;
    options.on_step      = on_step;
    options.observer     = tension.observer;
    StepEngine engine(topology, solid, mechanics, steps, load, initial, std::move(options));
    TensionResult result = engine.run();
    result.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }

  PermeabilityResult
  compute_permeability(const Topology &topology,
                       const SolidState &solid,
                       const MechanicsParameters &mechanics,
                       const double pressure_drop,
                       const std::array<bool, 2> &directions,
                       const std::vector<char> &bridged)
  {
    if (!(pressure_drop > 0))
      throw InputError("the permeability needs a positive pressure drop");
    NetworkSystem system(topology, solid, mechanics);
    NetworkState state = reference_state(topology);
    if (!bridged.empty())
    {
      if (bridged.size() != topology.n_channels())
        throw std::invalid_argument("compute_permeability: one bridged flag per channel expected");
      state.bridged = bridged;
    }
    const Box &box  = topology.box;
    const double mu = mechanics.material.viscosity;
    PermeabilityResult result;
    for (unsigned d = 0; d < 2; ++d)
    {
      if (!directions[d])
        continue;
      const double length = d == 0 ? box.width : box.height;
      BoundaryConditions conditions;
      conditions.fix_all_grains = true;
      if (topology.boundary == BoundaryKind::periodic)
        conditions.pressure_gradient[d] = -pressure_drop / length;
      else
      {
        const Side inlet                = d == 0 ? Side::left : Side::bottom,
                   outlet               = d == 0 ? Side::right : Side::top;
        conditions[inlet].fix_pressure  = true;
        conditions[inlet].pressure      = pressure_drop;
        conditions[outlet].fix_pressure = true;
        conditions[outlet].pressure     = 0;
      }
      // A box RVE whose liquid no longer connects the inlet to the outlet
      // side has K = 0 exactly (the solve would return round-off).
      if (topology.boundary != BoundaryKind::periodic &&
          !liquid_connects(topology,
                           state.bridged,
                           d == 0 ? Side::left : Side::bottom,
                           d == 0 ? Side::right : Side::top))
        continue;
      const NetworkSolution s = system.solve(state, conditions);
      Point mean_flux         = Point::Zero();
      for (unsigned c = 0; c < topology.n_channels(); ++c)
      {
        const Channel &ch = topology.channels[c];
        const double q    = 0.5 * (s.channel_flux[c][0] - s.channel_flux[c][1]); // from i to j
        mean_flux += q * (ch.end_points[1] - ch.end_points[0]);
      }
      for (unsigned f = 0; f < topology.n_boundary_faces(); ++f)
      {
        const BoundaryFace &face = topology.boundary_faces[f];
        mean_flux += s.face_flux[f] * (topology.vertices[face.vertices[1]].position -
                                       topology.vertices[face.vertices[0]].position);
      }
      mean_flux /= box.area();
      result.K.col(d) = mu * mean_flux * length / pressure_drop;
      if (topology.boundary != BoundaryKind::periodic)
      {
        double inflow = 0;
        for (unsigned v = 0; v < topology.n_vertices(); ++v)
          if (topology.vertices[v].sides & side_bit(d == 0 ? Side::left : Side::bottom))
            inflow += s.vertex_supply[v];
        const double width             = d == 0 ? box.height : box.width;
        result.K_from_boundary_flux[d] = mu * inflow * length / (pressure_drop * width);
      }
      result.mass_imbalance   = std::max(result.mass_imbalance, s.mass_imbalance);
      result.backward_error   = std::max(result.backward_error, s.backward_error);
      result.n_sealed_pockets = std::max(result.n_sealed_pockets, s.n_sealed_pockets);
    }
    return result;
  }

  double
  hexagonal_permeability(const double spacing, const double g)
  {
    const double r = std::sqrt(g);
    return spacing * spacing / 12 * (1 - r) * (1 - r) * (1 - r) / r;
  }
} // namespace hottear::micro
