#include <macro/base/exceptions.h>

#include <coupling/casting/rve_factory.h>

#include <limits>

namespace hottear::coupling
{
  void
  check_rve_available(const CouplingParameters &parameters)
  {
    if (parameters.rve == "granular")
      throw macro::InputError(
          "Coupling/RVE = granular: the granular RVE under a macroscopic load (micro's "
          "MicroModel::advance, issue 14) is not available yet in this build; use Coupling/RVE "
          "= dummy");
  }

  std::unique_ptr<micro::MicroModel>
  make_rve(const CouplingParameters &parameters,
           const DummyRve::Settings &dummy,
           const unsigned int point,
           const double start_time,
           const double temperature)
  {
    check_rve_available(parameters);
    DummyRve::Settings settings = dummy;
    for (const InjectedFailure &f : parameters.dummy.failures)
      if (f.point == point)
      {
        settings.failure_time = f.time;
        // retry: the first advance fails, its sub-steps pass; cut: the first
        // attempt and its sub-step retry fail, the cut step passes.
        settings.failure_count = f.kind == "retry" ? 1 :
                                 f.kind == "cut" ? 1 + (parameters.retry_substeps > 0 ? 1 : 0) :
                                                   std::numeric_limits<unsigned int>::max();
      }
    return std::make_unique<DummyRve>(settings, parameters.seed + point, start_time, temperature);
  }
} // namespace hottear::coupling
