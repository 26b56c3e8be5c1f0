// Bad input of the mechanics, feeding and criteria entries (issue 13): each
// refused with a message naming the entry, before any solve.
#include <deal.II/base/parameter_handler.h>

#include <macro/base/exceptions.h>
#include <macro/feeding/feeding_parameters.h>
#include <macro/mechanics/mechanics_model.h>

#include <gtest/gtest.h>

#include "prescribed_fields.h"

namespace
{
  using namespace hottear::macro;

  /** The message of the InputError that parsing @p scene throws ("" if none). */
  std::string
  parse_error(const std::string &scene)
  {
    dealii::ParameterHandler prm;
    MechanicsParameters::declare_parameters(prm);
    FeedingParameters::declare_parameters(prm);
    prm.parse_input_from_string(scene);
    try
    {
      MechanicsParameters mechanics;
      mechanics.parse_parameters(prm);
      FeedingParameters feeding;
      feeding.parse_parameters(prm);
    }
    catch (const InputError &error)
    {
      return error.what();
    }
    return "";
  }

  std::string
  solid_entry(const std::string &entry)
  {
    return "subsection Mechanics\nsubsection Solid\nset " + entry + "\nend\nend\n";
  }

  TEST(MechanicsInput, DefaultsAreValid)
  {
    EXPECT_EQ(parse_error(""), "");
  }

  TEST(MechanicsInput, PoissonRatioOutsideItsRange)
  {
    EXPECT_EQ(parse_error(solid_entry("Poisson ratio = 0.5")),
              "Mechanics/Solid/Poisson ratio = 0.5: it must lie in (-1, 0.5) (0.5 is "
              "incompressible, which the displacement formulation cannot represent)");
    EXPECT_EQ(parse_error(solid_entry("Poisson ratio = -1")).substr(0, 35),
              "Mechanics/Solid/Poisson ratio = -1:");
  }

  TEST(MechanicsInput, NonPositiveModulusOrViscosity)
  {
    EXPECT_EQ(parse_error(solid_entry("Young modulus hot = 0")),
              "Mechanics/Solid/Young modulus hot = 0: it must be positive (Pa)");
    EXPECT_EQ(parse_error(solid_entry("Young modulus cold = -7e10")),
              "Mechanics/Solid/Young modulus cold = -70000000000: it must be positive (Pa)");
    EXPECT_EQ(parse_error(solid_entry("Norton prefactor = 0")),
              "Mechanics/Solid/Norton prefactor = 0: it must be positive (Pa^-n/s)");
    EXPECT_EQ(parse_error(solid_entry("Norton exponent = 0.5")),
              "Mechanics/Solid/Norton exponent = 0.5: it must be at least 1 (1 is Newtonian "
              "creep)");
    EXPECT_EQ(parse_error("subsection Mechanics\nsubsection Mush\nset Liquid shear viscosity = "
                          "-1\nend\nend\n"),
              "Mechanics/Mush/Liquid shear viscosity = -1: it must be positive (Pa s)");
    EXPECT_EQ(parse_error("subsection Feeding\nset Liquid viscosity = 0\nend\n"),
              "Feeding/Liquid viscosity = 0: it must be positive (Pa s)");
  }

  TEST(MechanicsInput, CoherencyFractionOutsideZeroOne)
  {
    for (const std::string value : { "0", "1", "1.2" })
      EXPECT_EQ(parse_error("subsection Mechanics\nsubsection Mush\nset Coherency solid "
                            "fraction = " +
                            value + "\nend\nend\n"),
                "Mechanics/Mush/Coherency solid fraction = " + value +
                    ": a solid fraction strictly between 0 and 1 is needed");
  }

  TEST(MechanicsInput, BrittleRangeBoundsOutOfOrder)
  {
    EXPECT_EQ(parse_error("subsection Criteria\nset Brittle range lower solid fraction = 0.99\n"
                          "set Brittle range upper solid fraction = 0.9\nend\n"),
              "Criteria/Brittle range lower solid fraction = 0.99 and Criteria/Brittle range "
              "upper solid fraction = 0.9: they must satisfy 0 < lower < upper <= 1 (out of "
              "order?)");
  }

  /** The InputError of setting up mechanics with @p constraints on a slab (ids 0..3). */
  std::string
  setup_error(const MechanicsParameters::Constraints &constraints)
  {
    test_fields::PrescribedFields<2> fields(0.1, 0.01, 10, 2);
    MechanicsParameters p;
    p.constraints = constraints;
    MechanicsModel<2> model(p, fields.triangulation, fields.dof_handler);
    try
    {
      model.setup();
    }
    catch (const InputError &error)
    {
      return error.what();
    }
    return "";
  }

  TEST(MechanicsInput, ConstraintsLeavingRigidBodyModesFreeAreRefusedBeforeAnySolve)
  {
    MechanicsParameters::Constraints c;
    EXPECT_EQ(setup_error(c),
              "Mechanics/Constraints: the metal is free to move as a rigid body (translation "
              "along x; translation along y; rotation about z) with Fixed boundary ids = (none), "
              "Symmetry boundary ids = (none), Mould contact = free; fix or symmetry-constrain "
              "boundaries that stop it (no solve was attempted)");
    c.symmetry_ids = { 0, 1 }; // both ends along x: y translation free
    EXPECT_EQ(setup_error(c),
              "Mechanics/Constraints: the metal is free to move as a rigid body (translation "
              "along y) with Fixed boundary ids = (none), Symmetry boundary ids = 0, 1, Mould "
              "contact = free; fix or symmetry-constrain boundaries that stop it (no solve was "
              "attempted)");
    c.symmetry_ids = { 2 }; // bottom along y: x translation free
    EXPECT_NE(setup_error(c).find("(translation along x)"), std::string::npos);
    c.symmetry_ids = { 0, 2 };
    EXPECT_EQ(setup_error(c), "");
    c.symmetry_ids.clear();
    c.fixed_ids = { 0 };
    EXPECT_EQ(setup_error(c), "");
  }

  TEST(MechanicsInput, BoundaryIdNotOnTheMetal)
  {
    MechanicsParameters::Constraints c;
    c.fixed_ids = { 0, 9 };
    EXPECT_EQ(setup_error(c),
              "Mechanics/Constraints/Fixed boundary ids = 0, 9: boundary id 9 is not on the "
              "metal's boundary (the metal's boundary ids are 0, 1, 2, 3)");
  }
} // namespace
