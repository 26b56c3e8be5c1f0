#pragma once

#include <micro/rve/micro_model.h>

#include <coupling/casting/coupling_parameters.h>
#include <coupling/casting/dummy_rve.h>

#include <memory>

namespace hottear::coupling
{
  /**
   * Makes the RVE of one point (Coupling/RVE): the seam where the granular
   * RVE of micro/ plugs in next to the dummy. @p dummy holds the dummy's
   * macro-derived settings (laws, path); its injected failure is set here
   * from Coupling/Dummy/Failure for @p point. Throws InputError for an RVE
   * that this build cannot make.
   */
  std::unique_ptr<micro::MicroModel>
  make_rve(const CouplingParameters &parameters,
           const DummyRve::Settings &dummy,
           const unsigned int point,
           const double start_time,
           const double temperature);

  /** Checks that make_rve() can make Coupling/RVE (InputError naming the entry). */
  void
  check_rve_available(const CouplingParameters &parameters);
} // namespace hottear::coupling
