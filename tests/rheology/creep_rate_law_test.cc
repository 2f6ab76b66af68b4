// The creep rate law I*_eff = I_star (Omega / Omega_ref)^n (Sec. 2.4 after Eq. 2.17): the
// effective I*, f_q of the law built from a parameter file with it, the error without an
// imposed rate, and exponent 0 leaving the coefficients bit for bit unchanged.
#include "core/input_error.h"
#include "core/parameter_input.h"
#include "rheology/creep_rate_law.h"
#include "rheology/rheology_parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

using namespace granflow::rheology;

namespace
{
RheologyParameters parse_text(const std::string &name, const std::string &text)
{
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  dealii::ParameterHandler prm;
  RheologyParameters::declare_parameters(prm);
  granflow::read_parameters(prm, {path, {}});
  RheologyParameters rh;
  rh.parse_parameters(prm);
  return rh;
}

const std::string law_block = "subsection Rheology\n"
                              "  subsection Friction\n"
                              "    set I_star               = 1e-4\n"
                              "    set Creep rate exponent  = 1\n"
                              "    set Creep reference rate = 0.05\n"
                              "  end\n"
                              "end\n";
} // namespace



// n = 1: I* doubles with Omega (0.1 / 0.05 = 2); n = 0.5 and Omega = 4 Omega_ref: 2 I*;
// n = -1 halves it. Relative 1e-14 (one pow and one division).
TEST(CreepRateLaw, EffectiveIStar)
{
  CreepRateLaw law;
  law.reference_rate = 0.05;
  law.exponent       = 1.0;
  EXPECT_NEAR(law.effective_I_star(1e-4, 0.1), 2e-4, 2e-4 * 1e-14);
  law.exponent = 0.5;
  EXPECT_NEAR(law.effective_I_star(1e-4, 0.2), 2e-4, 2e-4 * 1e-14);
  law.exponent = -1.0;
  EXPECT_NEAR(law.effective_I_star(1e-4, 0.1), 5e-5, 5e-5 * 1e-14);
  // At the reference rate the law gives I_star itself.
  law.exponent = 0.7;
  EXPECT_DOUBLE_EQ(law.effective_I_star(3e-5, 0.05), 3e-5);
  // Exponent 0: I_star exactly, with or without a rate.
  law.exponent = 0.0;
  EXPECT_EQ(law.effective_I_star(4.85e-5, std::numeric_limits<double>::quiet_NaN()), 4.85e-5);
  EXPECT_EQ(law.effective_I_star(4.85e-5, 123.0), 4.85e-5);
}



// An active law without an imposed rate (or with a non-positive one) is an InputError naming
// the entry and the way to give the rate; never the constant I* silently.
TEST(CreepRateLaw, ActiveLawWithoutRateIsAnError)
{
  CreepRateLaw law;
  law.exponent = 1.0;
  try
  {
    law.effective_I_star(1e-4, std::numeric_limits<double>::quiet_NaN());
    ADD_FAILURE() << "no InputError";
  }
  catch (const granflow::InputError &e)
  {
    const std::string m = e.what();
    EXPECT_NE(m.find("Creep rate exponent"), std::string::npos) << m;
    EXPECT_NE(m.find("none was set"), std::string::npos) << m;
    EXPECT_NE(m.find("--rotation-frequency"), std::string::npos) << m;
  }
  EXPECT_THROW(law.effective_I_star(1e-4, -1.0), granflow::InputError);
  EXPECT_THROW(law.effective_I_star(1e-4, 0.0), granflow::InputError);

  const RheologyParameters rh = parse_text("creep_law_no_rate.prm", law_block);
  EXPECT_THROW(rh.create_friction_law(), granflow::InputError);
  EXPECT_THROW(rh.create_shear_viscosity(), granflow::InputError);
  RheologyParameters bad = rh;
  EXPECT_THROW(bad.set_imposed_rotation_rate(0.0), granflow::InputError);
  EXPECT_THROW(bad.set_imposed_rotation_rate(std::numeric_limits<double>::infinity()),
               granflow::InputError);
}



// f_q of the law from the parameter file at Omega = 0.1 rad/s = 2 Omega_ref: I*_eff = 2e-4,
// alpha1 = 0.48 (default), so at I = 2e-4 f_q = 1 - exp(-1) = 0.632120558829 and at I = 1e-4
// f_q = 1 - exp(-0.5^0.48) = 0.511774370284 (hand-computed); the same law with the constant
// I_star = 2e-4 gives the same f_q and mu to 1e-15.
TEST(CreepRateLaw, CreepFactorWithTheLaw)
{
  RheologyParameters rh = parse_text("creep_law.prm", law_block);
  EXPECT_EQ(rh.creep_rate_law.exponent, 1.0);
  EXPECT_EQ(rh.creep_rate_law.reference_rate, 0.05);
  rh.set_imposed_rotation_rate(0.1);
  EXPECT_NEAR(rh.effective_friction().I_star, 2e-4, 2e-4 * 1e-14);
  const auto law = rh.create_friction_law();
  EXPECT_NEAR(law->evaluate({2e-4, 1e-3, 5.0, 0.0}).f_q, 0.632120558829, 1e-12);
  EXPECT_NEAR(
      law->evaluate({1e-4, 1e-3, 5.0, 0.0}).f_q, 1.0 - std::exp(-std::pow(0.5, 0.48)), 1e-12);
  EXPECT_NEAR(law->evaluate({1e-4, 1e-3, 5.0, 0.0}).f_q, 0.511774370284, 1e-11);

  RheologyParameters constant =
      parse_text("creep_constant.prm",
                 "subsection Rheology\n  subsection Friction\n    set I_star = 2e-4\n  end\nend\n");
  const auto reference = constant.create_friction_law();
  for (const double I : {1e-6, 1e-4, 2e-4, 1e-2})
  {
    const auto a = law->evaluate({I, 1e-3, 5.0, 0.0});
    const auto b = reference->evaluate({I, 1e-3, 5.0, 0.0});
    EXPECT_NEAR(a.f_q, b.f_q, 1e-15) << "I = " << I;
    EXPECT_NEAR(a.mu, b.mu, 1e-15) << "I = " << I;
    EXPECT_NEAR(a.dmu_dI, b.dmu_dI, 1e-12 * std::abs(b.dmu_dI)) << "I = " << I;
  }
  // At the old rate Omega_ref the law is the constant I_star = 1e-4 again: f_q(1e-4) = 1 - 1/e.
  rh.set_imposed_rotation_rate(0.05);
  EXPECT_NEAR(
      rh.create_friction_law()->evaluate({1e-4, 1e-3, 5.0, 0.0}).f_q, 0.632120558829, 1e-12);
}



// Exponent 0 (the default): effective_friction() is `friction` bit for bit, with or without a
// rate, so every existing parameter file evaluates exactly as before.
TEST(CreepRateLaw, DefaultExponentChangesNothing)
{
  RheologyParameters rh = parse_text("creep_default.prm", "subsection Rheology\nend\n");
  EXPECT_EQ(rh.creep_rate_law.exponent, 0.0);
  EXPECT_FALSE(rh.creep_rate_law.active());
  EXPECT_EQ(rh.effective_friction().I_star, rh.friction.I_star);
  rh.set_imposed_rotation_rate(7.0);
  EXPECT_EQ(rh.effective_friction().I_star, rh.friction.I_star);
  const auto a = rh.create_friction_law()->evaluate({3e-5, 1e-3, 2.0, 0.0});
  const auto b = create_friction_law("generalized", rh.friction, rh.switches)
                     ->evaluate({3e-5, 1e-3, 2.0, 0.0});
  EXPECT_EQ(a.mu, b.mu);
  EXPECT_EQ(a.dmu_dI, b.dmu_dI);
}



// Bad entries name themselves: a negative reference rate, an exponent beyond +-10.
TEST(CreepRateLaw, BadEntriesAreNamed)
{
  for (const std::string &entry : {std::string("Creep reference rate = -1"),
                                   std::string("Creep reference rate = 0"),
                                   std::string("Creep rate exponent = 11")})
  {
    try
    {
      parse_text("creep_bad.prm",
                 "subsection Rheology\n  subsection Friction\n    set " + entry + "\n  end\nend\n");
      ADD_FAILURE() << "accepted " << entry;
    }
    catch (const std::exception &e)
    {
      const std::string name = entry.substr(0, entry.find(" ="));
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}
