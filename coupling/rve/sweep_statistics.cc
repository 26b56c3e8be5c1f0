#include <coupling/rve/sweep_statistics.h>
#include <coupling/scene/scene_io.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace hottear::coupling
{
  namespace
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();

    std::vector<std::string>
    split_csv_line(const std::string &line)
    {
      std::vector<std::string> cells;
      std::stringstream s(line);
      std::string cell;
      while (std::getline(s, cell, ','))
        cells.push_back(cell);
      return cells;
    }
  } // namespace

  double
  student_t_975(const unsigned dof)
  {
    static const double table[] = { 12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                    2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                    2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                    2.060,  2.056, 2.052, 2.048, 2.045, 2.042 };
    if (dof == 0)
      return nan;
    if (dof <= 30)
      return table[dof - 1];
    // Cornish-Fisher expansion about the normal quantile (error < 1e-4 beyond 30).
    const double z = 1.959963984540054, nu = dof;
    return z + (z * z * z + z) / (4 * nu) +
           (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * nu * nu);
  }

  SampleStatistics
  sample_statistics(const std::vector<double> &values)
  {
    SampleStatistics s;
    double sum = 0;
    for (const double v : values)
      if (std::isfinite(v))
      {
        ++s.n;
        sum += v;
      }
    s.mean = s.n > 0 ? sum / s.n : nan;
    if (s.n < 2)
    {
      s.standard_deviation = nan;
      s.ci95_half_width    = nan;
      return s;
    }
    double squares = 0;
    for (const double v : values)
      if (std::isfinite(v))
        squares += (v - s.mean) * (v - s.mean);
    s.standard_deviation = std::sqrt(squares / (s.n - 1));
    s.ci95_half_width    = student_t_975(s.n - 1) * s.standard_deviation / std::sqrt(double(s.n));
    return s;
  }

  StressCurve
  read_stress_curve(const std::string &file_name)
  {
    std::ifstream in(file_name);
    std::string line;
    if (!in || !std::getline(in, line))
      throw SceneError("Sweep: cannot read the tension history '" + file_name + "'.");
    const std::vector<std::string> header = split_csv_line(line);
    int strain_column = -1, stress_column = -1;
    for (std::size_t k = 0; k < header.size(); ++k)
    {
      if (header[k] == "strain")
        strain_column = static_cast<int>(k);
      if (header[k] == "stress_xx_Pa")
        stress_column = static_cast<int>(k);
    }
    if (strain_column < 0 || stress_column < 0)
      throw SceneError("Sweep: the tension history '" + file_name +
                       "' has no strain or stress_xx_Pa column.");
    StressCurve curve;
    while (std::getline(in, line))
    {
      const std::vector<std::string> cells = split_csv_line(line);
      if (cells.size() <= static_cast<std::size_t>(std::max(strain_column, stress_column)))
        continue;
      curve.strain.push_back(std::stod(cells[strain_column]));
      curve.stress.push_back(std::stod(cells[stress_column]));
    }
    return curve;
  }

  double
  stress_at(const StressCurve &curve, const double strain)
  {
    const auto &e = curve.strain;
    if (e.empty() || strain < e.front() || strain > e.back() * (1 + 1e-12))
      return nan;
    for (std::size_t k = 1; k < e.size(); ++k)
      if (strain <= e[k])
      {
        const double span = e[k] - e[k - 1];
        const double w    = span > 0 ? (strain - e[k - 1]) / span : 1;
        return (1 - w) * curve.stress[k - 1] + w * curve.stress[k];
      }
    return curve.stress.back();
  }

  double
  departure_strain(const StressCurve &ideal,
                   const StressCurve &none,
                   const double threshold,
                   const DepartureMeasure measure)
  {
    double initial_ratio = 1;
    if (measure == DepartureMeasure::initial_ratio)
    {
      const double s_id = stress_at(ideal, 0), s_none = stress_at(none, 0);
      if (!std::isfinite(s_id) || !std::isfinite(s_none) || s_id == 0 || s_none == 0)
        return nan;
      initial_ratio = s_none / s_id;
    }
    double previous_strain = nan, previous_excess = nan;
    for (std::size_t k = 0; k < none.strain.size(); ++k)
    {
      const double strain = none.strain[k];
      const double s_id   = stress_at(ideal, strain);
      if (!std::isfinite(s_id) || s_id == 0)
        continue;
      const double d      = measure == DepartureMeasure::relative
                                ? std::abs(none.stress[k] - s_id) / std::abs(s_id)
                                : std::abs(none.stress[k] / s_id / initial_ratio - 1);
      const double excess = d - threshold;
      if (excess > 0)
      {
        if (!std::isfinite(previous_excess))
          return strain;
        // Linear in the difference between the two records.
        return previous_strain +
               (strain - previous_strain) * (-previous_excess) / (excess - previous_excess);
      }
      previous_strain = strain;
      previous_excess = excess;
    }
    return nan;
  }
} // namespace hottear::coupling
