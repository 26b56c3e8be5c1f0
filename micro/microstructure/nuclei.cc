#include <micro/base/exceptions.h>
#include <micro/base/format.h>
#include <micro/base/random.h>
#include <micro/microstructure/nuclei.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace hottear::micro
{
  namespace
  {
    /** Uniform grid of buckets for the hard-core neighbour search. */
    class HardCoreGrid
    {
    public:
      HardCoreGrid(const Box &box, const double cell)
          : cell_size(cell), n_x(std::max(1, static_cast<int>(std::ceil(box.width / cell)))),
            n_y(std::max(1, static_cast<int>(std::ceil(box.height / cell)))),
            buckets(static_cast<std::size_t>(n_x) * n_y)
      {
      }

      bool
      is_free(const Point &p, const std::vector<Point> &points, const double r2) const
      {
        const int ix = cell_x(p), iy = cell_y(p);
        for (int j = std::max(0, iy - 1); j <= std::min(n_y - 1, iy + 1); ++j)
          for (int i = std::max(0, ix - 1); i <= std::min(n_x - 1, ix + 1); ++i)
            for (const unsigned k : buckets[static_cast<std::size_t>(j) * n_x + i])
              if ((points[k] - p).squaredNorm() < r2)
                return false;
        return true;
      }

      void
      add(const Point &p, const unsigned index)
      {
        buckets[static_cast<std::size_t>(cell_y(p)) * n_x + cell_x(p)].push_back(index);
      }

    private:
      int
      cell_x(const Point &p) const
      {
        return std::min(n_x - 1, std::max(0, static_cast<int>(p.x() / cell_size)));
      }
      int
      cell_y(const Point &p) const
      {
        return std::min(n_y - 1, std::max(0, static_cast<int>(p.y() / cell_size)));
      }

      double cell_size;
      int n_x, n_y;
      std::vector<std::vector<unsigned>> buckets;
    };

    /** Index of cell (x, y) along a Hilbert curve over a 2^16 x 2^16 grid. */
    std::uint64_t
    hilbert_index(std::uint32_t x, std::uint32_t y)
    {
      std::uint64_t d = 0;
      for (std::uint32_t s = 1u << 15; s > 0; s >>= 1)
      {
        const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
        d += static_cast<std::uint64_t>(s) * s * ((3 * rx) ^ ry);
        if (ry == 0)
        {
          if (rx == 1)
          {
            x = (s - 1) - (x & (s - 1));
            y = (s - 1) - (y & (s - 1));
          }
          std::swap(x, y);
        }
      }
      return d;
    }

    /**
     * Renumbers points along a Hilbert curve: neighbouring grains get nearby
     * numbers, so every array indexed by grain is walked with good memory
     * locality (this matters from ~10^5 grains on) and the sparse systems of
     * the mechanics come out with a small bandwidth. Deterministic.
     */
    void
    sort_along_hilbert_curve(std::vector<Point> &points, const Box &box)
    {
      const double scale = 65535.;
      std::vector<std::pair<std::uint64_t, unsigned>> keys(points.size());
      for (unsigned k = 0; k < points.size(); ++k)
      {
        const auto ix = static_cast<std::uint32_t>(points[k].x() / box.width * scale);
        const auto iy = static_cast<std::uint32_t>(points[k].y() / box.height * scale);
        keys[k]       = { hilbert_index(std::min(ix, 65535u), std::min(iy, 65535u)), k };
      }
      std::sort(keys.begin(), keys.end());
      std::vector<Point> sorted(points.size());
      for (unsigned k = 0; k < points.size(); ++k)
        sorted[k] = points[keys[k].second];
      points.swap(sorted);
    }
  } // namespace

  double
  box_edge_for(const unsigned n_grains, const double mean_grain_diameter)
  {
    return std::sqrt(n_grains * M_PI / 4.) * mean_grain_diameter;
  }

  std::vector<double>
  random_orientations(const unsigned n, const std::uint64_t seed)
  {
    RandomStream stream(seed, 1);
    std::vector<double> theta(n);
    for (auto &t : theta)
      t = stream.uniform(0., M_PI / 3.);
    return theta;
  }

  Nuclei
  generate_random_nuclei(const RandomNucleiParameters &parameters)
  {
    if (parameters.n_grains < 1)
      throw InputError("Number of grains = 0: an RVE needs at least 1 grain.");
    if (!(parameters.mean_grain_diameter > 0) || !std::isfinite(parameters.mean_grain_diameter))
      throw InputError("Mean grain diameter = " + format_number(parameters.mean_grain_diameter) +
                       " m: it must be a positive length.");
    if (parameters.mean_grain_diameter < 1e-9 || parameters.mean_grain_diameter > 1)
      throw InputError("Mean grain diameter = " + format_number(parameters.mean_grain_diameter) +
                       " m: outside [1e-9, 1] m, the lengths the tessellation resolves in double "
                       "precision (did you give micrometres instead of metres?).");
    if (!(parameters.minimum_separation >= 0) || parameters.minimum_separation >= 1.)
      throw InputError("Minimum separation = " + format_number(parameters.minimum_separation) +
                       ": it is a fraction of the mean grain diameter and must lie in [0, 1).");

    Nuclei nuclei;
    const auto edge = box_edge_for(parameters.n_grains, parameters.mean_grain_diameter);
    nuclei.box      = Box{ edge, edge };

    const double separation = parameters.minimum_separation * parameters.mean_grain_diameter;
    const double r2         = separation * separation;
    HardCoreGrid grid(nuclei.box, separation > 0 ? separation : parameters.mean_grain_diameter);
    RandomStream stream(parameters.seed, 0);

    // Random sequential addition. The hard-core area fraction at the default
    // separation is about 9 %, far below jamming, so a few tries per nucleus
    // suffice; the cap only turns an impossible request into an error.
    const unsigned max_tries = 10000;
    nuclei.positions.reserve(parameters.n_grains);
    for (unsigned k = 0; k < parameters.n_grains; ++k)
    {
      bool placed = false;
      for (unsigned attempt = 0; attempt < max_tries && !placed; ++attempt)
      {
        const Point p(stream.uniform() * edge, stream.uniform() * edge);
        if (separation == 0 || grid.is_free(p, nuclei.positions, r2))
        {
          grid.add(p, k);
          nuclei.positions.push_back(p);
          placed = true;
        }
      }
      if (!placed)
        throw InputError("Minimum separation = " + format_number(parameters.minimum_separation) +
                         ": could not place nucleus " + std::to_string(k) + " of " +
                         std::to_string(parameters.n_grains) + " after " +
                         std::to_string(max_tries) + " tries; lower the separation.");
    }
    sort_along_hilbert_curve(nuclei.positions, nuclei.box);
    nuclei.orientations = random_orientations(parameters.n_grains, parameters.seed);
    return nuclei;
  }

  void
  check_nuclei(const Nuclei &nuclei, const std::string &origin)
  {
    const Box &box = nuclei.box;
    if (!(box.width > 0) || !(box.height > 0) || !std::isfinite(box.width) ||
        !std::isfinite(box.height))
      throw InputError(origin + ": Box width = " + format_number(box.width) +
                       " m and Box height = " + format_number(box.height) +
                       " m: both must be positive lengths.");
    for (const double side : { box.width, box.height })
      if (side < 1e-9 || side > 1e3)
        throw InputError(origin + ": Box width = " + format_number(box.width) +
                         " m and Box height = " + format_number(box.height) +
                         " m: each must lie in [1e-9, 1e3] m, the lengths the tessellation "
                         "resolves in double precision.");
    if (nuclei.positions.empty())
      throw InputError(origin + ": no nuclei; an RVE needs at least 1 grain.");
    for (unsigned k = 0; k < nuclei.n_nuclei(); ++k)
    {
      const Point &p = nuclei.positions[k];
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
        throw InputError(origin + ": nucleus " + std::to_string(k) +
                         " has a non-finite position (" + format_number(p.x()) + ", " +
                         format_number(p.y()) + ").");
      if (!box.contains(p))
        throw InputError(origin + ": nucleus " + std::to_string(k) + " at (" +
                         format_number(p.x()) + ", " + format_number(p.y()) +
                         ") m lies outside the box [0, " + format_number(box.width) + "] x [0, " +
                         format_number(box.height) + "] m.");
    }
    if (nuclei.orientations.size() != nuclei.positions.size())
      throw InputError(origin + ": " + std::to_string(nuclei.orientations.size()) +
                       " orientations for " + std::to_string(nuclei.positions.size()) + " nuclei.");
  }

  Nuclei
  read_nuclei_csv(const std::string &file_name, const Box &box, const std::uint64_t seed)
  {
    std::ifstream in(file_name);
    if (!in)
      throw InputError("Nuclei file '" + file_name + "' cannot be opened for reading.");

    Nuclei nuclei;
    nuclei.box = box;
    std::string line;
    unsigned line_number = 0;
    bool seen_data       = false;
    while (std::getline(in, line))
    {
      ++line_number;
      if (!line.empty() && line.back() == '\r')
        line.pop_back();
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos || line[first] == '#')
        continue;

      std::vector<std::string> fields;
      std::stringstream row(line);
      std::string field;
      while (std::getline(row, field, ','))
        fields.push_back(field);
      if (!line.empty() && line.back() == ',')
        fields.emplace_back();

      const auto where = "Nuclei file '" + file_name + "', line " + std::to_string(line_number);
      // A header is allowed as the first non-comment line only.
      const bool numeric_start = line.find_first_of("0123456789.+-", first) == first;
      if (!seen_data && !numeric_start)
      {
        seen_data = true;
        continue;
      }
      seen_data = true;
      if (fields.size() != 2)
        throw InputError(where + ": expected 2 columns (x,y in metres), found " +
                         std::to_string(fields.size()) + ": '" + line + "'.");
      double xy[2];
      for (unsigned c = 0; c < 2; ++c)
      {
        std::size_t consumed = 0;
        try
        {
          xy[c] = std::stod(fields[c], &consumed);
        }
        catch (const std::exception &)
        {
          consumed = 0;
        }
        const auto rest = fields[c].find_first_not_of(" \t", consumed);
        if (consumed == 0 || rest != std::string::npos)
          throw InputError(where + ", column " + std::to_string(c + 1) + ": '" + fields[c] +
                           "' is not a number.");
        if (!std::isfinite(xy[c]))
          throw InputError(where + ", column " + std::to_string(c + 1) + ": '" + fields[c] +
                           "' is not a finite number.");
      }
      nuclei.positions.emplace_back(xy[0], xy[1]);
    }
    if (nuclei.positions.empty())
      throw InputError("Nuclei file '" + file_name + "' holds no nuclei.");
    nuclei.orientations = random_orientations(nuclei.n_nuclei(), seed);
    check_nuclei(nuclei, "Nuclei file '" + file_name + "'");
    return nuclei;
  }
} // namespace hottear::micro
