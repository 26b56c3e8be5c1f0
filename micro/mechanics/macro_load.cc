#include <micro/mechanics/macro_load.h>

#include <stdexcept>

namespace hottear::micro
{
  Eigen::Matrix2d
  strain_rate_tensor(const std::array<double, 3> &c)
  {
    Eigen::Matrix2d D;
    D << c[0], c[2], c[2], c[1];
    return D;
  }

  Eigen::Matrix2d
  deviatoric(const Eigen::Matrix2d &D)
  {
    return D - 0.5 * D.trace() * Eigen::Matrix2d::Identity();
  }

  BoundaryConditions
  macro_conditions(const Eigen::Matrix2d &D,
                   const double P,
                   const MacroFeeding feeding,
                   const SupplyRule supply)
  {
    BoundaryConditions c;
    c.macro.active      = true;
    const Eigen::Matrix2d symmetric = 0.5 * (D + D.transpose());
    c.macro.strain_rate = feeding == MacroFeeding::undrained ? deviatoric(symmetric) : symmetric;
    c.macro.pressure    = P;
    c.macro.feeding     = feeding;
    c.macro.supply      = supply;
    c.reference_pressure = P;
    return c;
  }

  Eigen::Matrix2d
  periodic_permeability(NetworkSystem &system, const NetworkState &state, const double viscosity)
  {
    const Topology &topology = system.topology();
    if (topology.boundary != BoundaryKind::periodic)
      throw std::invalid_argument("periodic_permeability: needs a periodic RVE");
    const Eigen::Matrix2d F = Eigen::Matrix2d::Identity() + state.displacement_gradient;
    const double area       = deformed_area(topology.box, state.displacement_gradient);
    Eigen::Matrix2d K = Eigen::Matrix2d::Zero();
    for (unsigned d = 0; d < 2; ++d)
    {
      BoundaryConditions conditions;
      conditions.fix_all_grains       = true;
      conditions.pressure_gradient[d] = -1.0; // Pa/m
      const NetworkSolution s         = system.solve(state, conditions);
      Point mean_flux                 = Point::Zero();
      for (unsigned c = 0; c < topology.n_channels(); ++c)
      {
        const Channel &ch = topology.channels[c];
        const double q    = 0.5 * (s.channel_flux[c][0] - s.channel_flux[c][1]); // from i to j
        mean_flux += q * (F * (ch.end_points[1] - ch.end_points[0]));
      }
      K.col(d) = viscosity * mean_flux / area; // K = mu q / |grad p|
    }
    return K;
  }
} // namespace hottear::micro
