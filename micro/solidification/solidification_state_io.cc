// Checkpoints of the solidification state (GranularRve::save / load): every
// member advance() changes, so that a loaded RVE continues bit for bit.

#include <micro/solidification/rve_solidification.h>
#include <micro/solidification/wedge_solidification.h>

namespace hottear::micro
{
  void
  WedgeSolidificationBatch::write_state(BinaryWriter &out) const
  {
    out.put(temperature_);
    out.put<std::uint8_t>(eutectic_);
    out.put_vector(heights);
    out.put_vector(solid_fractions_);
    out.put_vector(front_speeds_);
    out.put_vector(eutectic_fractions_);
    out.put_vector(rates);
    out.put_vector(previous_fractions);
    out.put_vector(previous_steps);
    out.put_vector(flags);
    out.put_vector(profiles);
    out.put_vector(previous_profiles);
  }

  void
  WedgeSolidificationBatch::read_state(BinaryReader &in)
  {
    temperature_               = in.get<double>("the solidification temperature");
    eutectic_                  = in.get<std::uint8_t>("the eutectic flag") != 0;
    const std::size_t n        = heights.size();
    heights                    = in.get_vector<double>("the triangle heights", n);
    solid_fractions_           = in.get_vector<double>("the triangle solid fractions", n);
    front_speeds_              = in.get_vector<double>("the front speeds", n);
    eutectic_fractions_        = in.get_vector<double>("the eutectic fractions", n);
    rates                      = in.get_vector<double>("the solidification rates", n);
    previous_fractions         = in.get_vector<double>("the previous solid fractions", n);
    previous_steps             = in.get_vector<double>("the previous sub-steps", n);
    flags                      = in.get_vector<std::uint8_t>("the triangle flags", n);
    profiles                   = in.get_vector<double>("the back-diffusion profiles", profiles.size());
    previous_profiles          = in.get_vector<double>("the previous profiles", previous_profiles.size());
  }

  void
  RveSolidification::write_state(BinaryWriter &out) const
  {
    triangles.write_state(out);
    out.put_vector(state.channel_solid_fraction);
    out.put_vector(state.face_solid_fraction);
    out.put_vector(state.corner_radius);
    out.put<std::uint8_t>(state.pipe_radius_from_corners);
    out.put_vector(bridged_);
    out.put_vector(closure_temperature_);
    out.put(time_);
    out.put(solid_fraction_);
  }

  void
  RveSolidification::read_state(BinaryReader &in)
  {
    triangles.read_state(in);
    state.channel_solid_fraction =
        in.get_vector<double>("the channel solid fractions", state.channel_solid_fraction.size());
    state.face_solid_fraction =
        in.get_vector<double>("the face solid fractions", state.face_solid_fraction.size());
    state.corner_radius = in.get_vector_up_to<double>("the corner radii", topology->n_vertices());
    state.pipe_radius_from_corners = in.get<std::uint8_t>("the pipe radius flag") != 0;
    bridged_             = in.get_vector<char>("the bridges", bridged_.size());
    closure_temperature_ = in.get_vector<double>("the closure temperatures", closure_temperature_.size());
    time_                = in.get<double>("the solidification time");
    solid_fraction_      = in.get<double>("the solid fraction");
  }
} // namespace hottear::micro
