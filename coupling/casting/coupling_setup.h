#pragma once

#include <macro/feeding/feeding_parameters.h>
#include <macro/material/solidification_path.h>
#include <macro/mechanics/mechanics_parameters.h>

#include <coupling/casting/coupling_parameters.h>
#include <coupling/casting/dummy_rve.h>

namespace hottear::coupling
{
  /**
   * The cross-section checks of a coupled casting scene (InputError naming
   * the entries): Coupling needs Mechanics/Enabled, a 2-D geometry and an
   * RVE this build can make. Nothing to check when Coupling/Mode = none.
   */
  void
  check_coupled_scene(const CouplingParameters &coupling,
                      const macro::MechanicsParameters &mechanics,
                      const unsigned int dimension);

  /**
   * The dummy RVE's settings from the scene: its laws are the macro model's
   * own (Mechanics/Mush liquid viscosities, Feeding's Kozeny-Carman,
   * cavitation pressure and shrinkage, g_s(T) of @p path) with the
   * Coupling/Dummy factors. @p path must outlive the RVEs.
   */
  DummyRve::Settings
  dummy_settings(const CouplingParameters &coupling,
                 const macro::MechanicsParameters &mechanics,
                 const macro::FeedingParameters &feeding,
                 const macro::SolidificationPath &path);
} // namespace hottear::coupling
