#include <micro/channel/channel_element.h>

#include <algorithm>
#include <cmath>

namespace hottear::micro
{
  ChannelOverlap
  channel_overlap(const double interface_length, const double delta_t)
  {
    ChannelOverlap o;
    o.L    = interface_length;
    o.L_c  = std::max(0., interface_length - std::abs(delta_t));
    o.L_ja = 0.5 * interface_length - 0.5 * delta_t;
    o.L_ia = interface_length - o.L_ja;
    o.L_jb = 0.5 * interface_length + 0.5 * delta_t;
    o.L_ib = interface_length - o.L_jb;
    o.L_a = o.L_b = interface_length;
    return o;
  }

  ChannelOverlap
  channel_overlap(const FaceExtent &a, const FaceExtent &b, const double delta_t)
  {
    const double b_begin = b.begin + delta_t, b_end = b.end + delta_t;
    const double lo = std::max(a.begin, b_begin), hi = std::min(a.end, b_end);
    const double centre = 0.5 * (lo + hi);
    ChannelOverlap o;
    o.L_a  = a.length();
    o.L_b  = b.length();
    o.L    = std::max(o.L_a, o.L_b);
    o.L_c  = std::max(0., hi - lo);
    o.L_ia = centre - a.begin;
    o.L_ja = a.end - centre;
    o.L_ib = centre - b_begin;
    o.L_jb = b_end - centre;
    return o;
  }

  ChannelCoefficients
  channel_coefficients(const double h, const ChannelOverlap &overlap, const ChannelMaterial &material)
  {
    const double mu      = material.viscosity;
    const double L_min   = material.minimum_overlap * overlap.L;
    const bool   facing  = overlap.L_c >= L_min && overlap.L_c > 0;
    const double L_c     = facing ? overlap.L_c : L_min;
    const double r_p     = material.pipe_radius;
    ChannelCoefficients c;
    c.C1 = 2 * h * h * h / (3 * mu * L_c) +
           M_PI * r_p * r_p * r_p * r_p / (8 * mu * material.mean_grain_diameter * L_c);
    if (facing)
      {
        const double ratio = L_c / (2 * h);
        c.C2               = mu * ratio * ratio * ratio;
        c.C3               = mu * ratio;
      }
    return c;
  }

  Eigen::Matrix<double, 6, 6>
  channel_matrix(const double h, const ChannelOverlap &o, const ChannelCoefficients &c)
  {
    Eigen::Matrix<double, 6, 6> E;
    // clang-format off
    E <<  c.C1,  -c.C1, -o.L_ia,  o.L_ib,     h,     h,
         -c.C1,   c.C1, -o.L_ja,  o.L_jb,    -h,    -h,
          o.L_ia, o.L_ja,  c.C2,   -c.C2,     0,     0,
         -o.L_ib, -o.L_jb, -c.C2,   c.C2,     0,     0,
            -h,      h,      0,      0,    c.C3, -c.C3,
            -h,      h,      0,      0,   -c.C3,  c.C3;
    // clang-format on
    return E;
  }
} // namespace hottear::micro
