#pragma once

// Statistics of a sweep over seeds: the mean and the 95 % confidence
// interval (Student t), and the quantities read off a tension history
// (stress at a strain, onset of the departure of no feeding from ideal
// feeding).

#include <string>
#include <vector>

namespace hottear::coupling
{
  /** Mean and 95 % confidence interval of the finite values of a sample. */
  struct SampleStatistics
  {
    /** Number of finite values used (NaN values, e.g. a strain never reached, are left out). */
    unsigned n  = 0;
    double mean = 0;
    /** Sample standard deviation (n - 1 in the denominator); NaN for n < 2. */
    double standard_deviation = 0;
    /** t_{0.975, n-1} s / sqrt(n); NaN for n < 2 (no interval from one value). */
    double ci95_half_width = 0;
  };

  /** The two-sided 97.5 % quantile of Student's t with @p dof degrees of freedom (>= 1). */
  double
  student_t_975(unsigned dof);

  /** Statistics of the finite entries of @p values (n = 0: mean NaN). */
  SampleStatistics
  sample_statistics(const std::vector<double> &values);

  /** Strain and stress_xx (Pa) of a tension history, in order of strain. */
  struct StressCurve
  {
    std::vector<double> strain, stress;
  };

  /**
   * Reads the strain and stress_xx_Pa columns of a history.csv (by their
   * header names). Throws SceneError naming @p file_name if it cannot.
   */
  StressCurve
  read_stress_curve(const std::string &file_name);

  /** stress_xx linearly interpolated at @p strain; NaN outside the curve (a strain not reached). */
  double
  stress_at(const StressCurve &curve, double strain);

  /** How departure_strain() measures the difference of no feeding from ideal feeding. */
  enum class DepartureMeasure
  {
    /** d = |stress_none - stress_ideal| / |stress_ideal|. */
    relative,
    /**
     * d = |(stress_none / stress_ideal) / (stress_none / stress_ideal at
     * strain 0) - 1|: the growth of the ratio beyond its value at the start,
     * where the no-flux side already stiffens the RVE.
     */
    initial_ratio
  };

  /**
   * The first strain at which no feeding departs from ideal feeding: where
   * the difference d (@p measure) first exceeds @p threshold, evaluated at
   * the no-feeding records (ideal interpolated there) and linearly
   * interpolated between the last record below and the first above; 0 if
   * it exceeds at strain 0. NaN if it never does.
   */
  double
  departure_strain(const StressCurve &ideal,
                   const StressCurve &none,
                   double threshold,
                   DepartureMeasure measure = DepartureMeasure::relative);
} // namespace hottear::coupling
