#pragma once

#include <macro/material/tabulated_path.h>
#include <macro/thermal/thermal_parameters.h>
#include <micro/solidification/alloy.h>

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace hottear::coupling
{
  /**
   * The scene entries of `Material/Solidification path = micro` (subsection
   * `Micro path` of a casting scene): how the RVE that gives the path is
   * built and cooled. The alloy's phase diagram comes from the Material
   * entries (see micro_alloy()). docs/macro.md, "The micro path".
   */
  struct MicroPathParameters
  {
    /** -dT/dt of the RVE, K/s (> 0). */
    double cooling_rate = 1.;
    /** Solute diffusivity in the solid D_s, m^2/s (>= 0; 0 = Scheil). */
    double solid_diffusivity = 3e-13;
    /** Grains of the random Voronoi RVE. */
    unsigned int n_grains = 50;
    /** Mean grain diameter D_av, m (> 0). */
    double mean_grain_diameter = 100e-6;
    /** Seed of the nuclei and orientations. */
    std::uint64_t seed = 1;
    /** Temperature step between table rows, K (> 0, at most Material/Eutectic interval). */
    double temperature_step = 0.25;
    /** Finite volumes of each triangle's solid (back-diffusion). */
    unsigned int grid_cells = 20;

    /** Declares subsection `Micro path` into @p prm. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** Reads subsection `Micro path` back (checks are in compute_micro_path()). */
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };

  /**
   * micro's alloy for the casting's Material entries: T_m = Melting
   * temperature, k = Partition coefficient, T_E = Solidus temperature, the
   * liquidus T_m + m c_0 = Liquidus temperature with micro's default c_0 =
   * 1 wt% (so m = Liquidus temperature - Melting temperature, K/wt%; g_s(T)
   * depends on m and c_0 only through m c_0), D_s = Micro path/Solid
   * diffusivity; every other field keeps micro's default (Al-Cu).
   */
  micro::AlloyParameters
  micro_alloy(const macro::ThermalParameters::Material &material,
              const MicroPathParameters &parameters);

  /**
   * Checks the entries compute_micro_path() uses (the Material phase diagram,
   * the Micro path entries and how they relate). Throws macro::InputError
   * starting with "Material/Solidification path = micro" and naming them.
   */
  void
  check_micro_path(const macro::ThermalParameters::Material &material,
                   const MicroPathParameters &parameters);

  /** What cooling the RVE gave. */
  struct MicroPathResult
  {
    /**
     * micro's g_s(T) (RveSolidification::solid_fraction()) at every step
     * above the eutectic temperature, cooling order, from (liquidus, 0).
     */
    std::vector<macro::PathPoint> primary;
    /** The liquid left at T_E, which micro turns eutectic at once (0 if none). */
    double eutectic_fraction = 0.;
    unsigned int n_grains    = 0;
    /** Grain-boundary channels (two mirror triangles, one solution each) of the RVE. */
    unsigned int n_channels       = 0;
    unsigned int n_boundary_faces = 0;
    /** Cooling steps micro took (rows of its history). */
    unsigned int n_steps = 0;
    /** Tessellation and cooling, s. */
    double wall_seconds = 0.;
  };

  /**
   * Builds a random Voronoi RVE and cools it with micro's RveSolidification
   * (back-diffusion per elementary triangle, coalescence) at the constant
   * rate from the liquidus to the eutectic, through micro's
   * cool_to_solid_fraction(). Checks the entries first; every failure
   * (entries, tessellation, solidification) is a macro::InputError that
   * starts with "Material/Solidification path = micro" and names the
   * entries involved.
   */
  MicroPathResult
  compute_micro_path(const macro::ThermalParameters::Material &material,
                     const MicroPathParameters &parameters);

  /**
   * The table the casting model uses: @p result's primary path, then the
   * eutectic jump released linearly over [Solidus temperature, Solidus
   * temperature + Eutectic interval] (TabulatedPath::with_eutectic_release).
   */
  std::unique_ptr<macro::TabulatedPath>
  make_micro_path(const MicroPathResult &result,
                  const macro::ThermalParameters::Material &material);

  /** Writes @p path as CSV `temperature_K,solid_fraction`, cooling order, full precision. */
  void
  write_path_csv(const macro::TabulatedPath &path, std::ostream &out);
} // namespace hottear::coupling
