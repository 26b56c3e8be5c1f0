#pragma once

#include <deal.II/base/symmetric_tensor.h>

#include <string>

namespace hottear::macro
{
  /**
   * The history of one quadrature point of the mechanics (docs/theory.md,
   * "Macro mechanics"). Tensors are 3-D in every case: in plane strain (dim =
   * 2) the zz strain is zero and the zz stress is what the law gives. SI
   * units: Pa, m/m, 1/s, K.
   */
  struct MaterialPointState
  {
    /** Cauchy stress (Pa). */
    dealii::SymmetricTensor<2, 3> stress;
    /** Total (kinematic) small strain. */
    dealii::SymmetricTensor<2, 3> strain;
    /** Thermal strain accumulated since the point became coherent. */
    dealii::SymmetricTensor<2, 3> thermal_strain;
    /** Viscoplastic strain of the solid law. */
    dealii::SymmetricTensor<2, 3> viscoplastic_strain;
    /** Total strain rate over the last step (1/s). */
    dealii::SymmetricTensor<2, 3> strain_rate;
    /** Trace of the thermal strain rate over the last step (1/s; 0 where not coherent). */
    double thermal_volumetric_rate = 0.;
    /** Accumulated equivalent viscoplastic strain. */
    double equivalent_viscoplastic_strain = 0.;
    /** Accumulated tensile strain while g_s was in the brittle range (Criteria/). */
    double brittle_strain = 0.;
    /**
     * The thermal model's time in the brittle range (s, since t = 0) at this
     * point at the end of the last step, when the mechanics is given it
     * (MechanicsModel::set_brittle_range_time()).
     */
    double brittle_range_time = 0.;
    double temperature    = 0.;
    double solid_fraction = 0.;
    /** g_s at or above Mechanics/Mush/Coherency solid fraction at the end of the step. */
    bool coherent = false;
  };

  /** What a law is given for one step at one quadrature point. */
  struct LawInput
  {
    /** Increment of the total strain over the step. */
    dealii::SymmetricTensor<2, 3> strain_increment;
    /** Increment of the thermal strain over the step (zero where no thermal stress arises). */
    dealii::SymmetricTensor<2, 3> thermal_strain_increment;
    /** Step length (s), > 0. */
    double time_step = 1.;
    /** Temperature (K) and solid fraction at the end of the step. */
    double temperature    = 0.;
    double solid_fraction = 0.;
  };

  /** What a law returns: the end-of-step stress and d(stress)/d(strain increment). */
  struct LawResult
  {
    dealii::SymmetricTensor<2, 3> stress;
    /** Consistent (algorithmic) tangent, Pa. */
    dealii::SymmetricTensor<4, 3> tangent;
    /** Increment of the viscoplastic strain (zero for purely viscous laws). */
    dealii::SymmetricTensor<2, 3> viscoplastic_strain_increment;
    /** False if the law's local iteration failed; the step is then cut. */
    bool converged = true;
  };

  /**
   * A constitutive law at a quadrature point: the stress at the end of a step
   * and its consistent tangent, for a strain increment, given T, g_s and the
   * point's history. Implementations: ElastoViscoplasticLaw (solid and
   * coherent mush), LinearViscousLaw (liquid and non-coherent mush) and
   * ViscosityTensorLaw (a 3 x 3 Voigt viscosity, the form of the RVE's
   * effective tangent). Laws are stateless: the history lives in
   * MaterialPointState and is owned by the model.
   */
  class ConstitutiveLaw
  {
  public:
    virtual ~ConstitutiveLaw() = default;

    /** Stress and tangent at the end of the step; @p old is the state at its start. */
    virtual LawResult
    update(const LawInput &input, const MaterialPointState &old) const = 0;

    /** A short name for messages and output ("norton-hoff", "linear viscous", ...). */
    virtual std::string
    name() const = 0;
  };
} // namespace hottear::macro
