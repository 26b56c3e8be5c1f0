#include <macro/base/exceptions.h>

#include <coupling/casting/coupled_laws.h>

#include <cmath>
#include <cstdint>
#include <istream>
#include <limits>
#include <ostream>

namespace hottear::coupling
{
  namespace
  {
    dealii::Tensor<2, 3>
    to_tensor(const std::array<std::array<double, 3>, 3> &v)
    {
      dealii::Tensor<2, 3> t;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          t[i][j] = v[i][j];
      return t;
    }
  } // namespace

  Exchange
  make_exchange(const std::array<double, 3> &location,
                const micro::MacroOutput &output,
                const double permeability_length,
                const double kozeny_carman_constant)
  {
    Exchange e;
    e.valid    = output.status != micro::MicroStatus::failed;
    e.location = location;
    e.tangent  = output.tangent;
    const double k = macro::KozenyCarman<2>(permeability_length, kozeny_carman_constant)
                         .scalar(output.solid_fraction);
    for (unsigned int i = 0; i < 3; ++i)
      e.permeability_ratio[i] = output.permeability[i] / k;
    return e;
  }

  template <int dim>
  CoupledLaws<dim>::CoupledLaws(const CouplingParameters &parameters,
                                const double permeability_length,
                                const double kozeny_carman_constant)
      : parameters(parameters), kozeny_carman(permeability_length, kozeny_carman_constant)
  {
  }

  template <int dim>
  void
  CoupledLaws<dim>::set(const std::vector<Exchange> &exchanges)
  {
    current = exchanges;
    laws.clear();
    for (const Exchange &e : current)
      laws.emplace_back(to_tensor(e.tangent));
  }

  template <int dim>
  double
  CoupledLaws<dim>::change(const std::vector<Exchange> &next) const
  {
    double largest = 0.;
    for (std::size_t i = 0; i < next.size(); ++i)
    {
      if (!next[i].valid)
        continue;
      // A point without a previous answer: the macro law was used, so the
      // step has to be solved again with the RVE's.
      if (i >= current.size() || !current[i].valid)
        return std::numeric_limits<double>::infinity();
      double diff = 0., size = 0.;
      for (unsigned int r = 0; r < 3; ++r)
        for (unsigned int c = 0; c < 3; ++c)
        {
          diff += std::pow(next[i].tangent[r][c] - current[i].tangent[r][c], 2);
          size += std::pow(current[i].tangent[r][c], 2);
        }
      largest = std::max(largest, std::sqrt(diff / std::max(size, 1e-300)));
      double kdiff = 0., ksize = 0.;
      for (unsigned int r = 0; r < 3; ++r)
      {
        kdiff += std::pow(next[i].permeability_ratio[r] - current[i].permeability_ratio[r], 2);
        ksize += std::pow(current[i].permeability_ratio[r], 2);
      }
      largest = std::max(largest, std::sqrt(kdiff / std::max(ksize, 1e-300)));
    }
    return largest;
  }

  template <int dim>
  int
  CoupledLaws<dim>::nearest(const dealii::Point<dim> &point, const double solid_fraction) const
  {
    if (solid_fraction < parameters.window_lower || solid_fraction > parameters.window_upper)
      return -1;
    int best          = -1;
    double best_dist2 = parameters.influence_radius * parameters.influence_radius;
    for (std::size_t i = 0; i < current.size(); ++i)
      if (current[i].valid)
      {
        double d2 = 0.;
        for (unsigned int d = 0; d < dim; ++d)
          d2 += std::pow(point[d] - current[i].location[d], 2);
        if (d2 < best_dist2)
        {
          best_dist2 = d2;
          best       = static_cast<int>(i);
        }
      }
    return best;
  }

  template <int dim>
  const macro::ConstitutiveLaw *
  CoupledLaws<dim>::law(const dealii::Point<dim> &point, const double solid_fraction) const
  {
    const int i = nearest(point, solid_fraction);
    if (i < 0)
      return nullptr;
    ++const_cast<CoupledLaws *>(this)->n_law_uses;
    return &laws[i];
  }

  template <int dim>
  dealii::SymmetricTensor<2, dim>
  CoupledLaws<dim>::permeability(const dealii::Point<dim> &point,
                                 const double solid_fraction) const
  {
    const int i = nearest(point, solid_fraction);
    if (i < 0)
      return kozeny_carman.permeability(point, solid_fraction);
    ++const_cast<CoupledLaws *>(this)->n_permeability_uses;
    const double k = kozeny_carman.scalar(solid_fraction);
    const auto &r  = current[i].permeability_ratio;
    dealii::SymmetricTensor<2, dim> K;
    K[0][0] = k * r[0];
    K[1][1] = k * r[1];
    K[0][1] = k * r[2];
    for (unsigned int d = 2; d < dim; ++d)
      K[d][d] = k;
    return K;
  }

  template <int dim>
  void
  CoupledLaws<dim>::save(std::ostream &out) const
  {
    const std::uint64_t n = current.size();
    out.write(reinterpret_cast<const char *>(&n), sizeof(n));
    for (const Exchange &e : current)
    {
      const std::uint8_t valid = e.valid;
      out.write(reinterpret_cast<const char *>(&valid), 1);
      out.write(reinterpret_cast<const char *>(&e.location), sizeof(e.location));
      out.write(reinterpret_cast<const char *>(&e.tangent), sizeof(e.tangent));
      out.write(reinterpret_cast<const char *>(&e.permeability_ratio), sizeof(e.permeability_ratio));
    }
    // The use counts are summary.json's: a resumed run continues them.
    for (const unsigned long uses : { n_law_uses, n_permeability_uses })
      out.write(reinterpret_cast<const char *>(&uses), sizeof(uses));
  }

  template <int dim>
  void
  CoupledLaws<dim>::load(std::istream &in)
  {
    std::uint64_t n = 0;
    in.read(reinterpret_cast<char *>(&n), sizeof(n));
    if (!in || n > (1u << 24))
      throw macro::SolverError("two-way exchange: a corrupt number of points");
    std::vector<Exchange> exchanges(n);
    for (Exchange &e : exchanges)
    {
      std::uint8_t valid = 0;
      in.read(reinterpret_cast<char *>(&valid), 1);
      e.valid = valid != 0;
      in.read(reinterpret_cast<char *>(&e.location), sizeof(e.location));
      in.read(reinterpret_cast<char *>(&e.tangent), sizeof(e.tangent));
      in.read(reinterpret_cast<char *>(&e.permeability_ratio), sizeof(e.permeability_ratio));
    }
    for (unsigned long *uses : { &n_law_uses, &n_permeability_uses })
      in.read(reinterpret_cast<char *>(uses), sizeof(*uses));
    if (!in)
      throw macro::SolverError("two-way exchange: the file is truncated");
    set(exchanges);
  }

  template class CoupledLaws<2>;
  template class CoupledLaws<3>;
} // namespace hottear::coupling
