// The friction-law registry: a law registered here, in the test only, is selectable by name
// through the parameter-file path (declare -> parse -> build -> evaluate), appears in the
// Selection and the help text, and an unknown name is an InputError listing the allowed names.
#include "core/input_error.h"
#include "core/parameter_input.h"
#include "rheology/friction_law.h"
#include "rheology/rheology_parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace granflow::rheology;

namespace
{
/**
 * Eq. 2.14 linearised for I << I_o: mu = mu_o + b I with b = (mu_inf - mu_o) / I_o. Not part of
 * the library; it exists to show that a law registered outside granflow_rheology is selectable.
 */
class LinearFriction : public FrictionLaw
{
public:
  explicit LinearFriction(const FrictionCoefficients &c)
      : mu_o(c.mu_o)
      , slope((c.mu_inf - c.mu_o) / c.I_o)
  {
  }

  FrictionResult evaluate(const DimensionlessNumbers &n) const override
  {
    FrictionResult r;
    r.mu_I   = mu_o + slope * n.I;
    r.mu     = r.mu_I;
    r.dmu_dI = slope;
    return r;
  }

  std::string name() const override { return "linear"; }

private:
  double mu_o, slope;
};

const FrictionLawRegistration
    linear_registration("linear",
                        "mu = mu_o + (mu_inf - mu_o) I / I_o, Eq. 2.14 for I << I_o",
                        [](const FrictionCoefficients &c, const FactorSwitches &)
                        { return std::make_unique<LinearFriction>(c); });



std::string write_prm(const std::string &name, const std::string &text)
{
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}



// declare -> read the file (and overrides) -> parse, as `granflow solve` does.
RheologyParameters parse_file(const std::string &path, const std::vector<std::string> &sets = {})
{
  dealii::ParameterHandler prm;
  RheologyParameters::declare_parameters(prm);
  granflow::read_parameters(prm, {path, sets});
  RheologyParameters rh;
  rh.parse_parameters(prm);
  return rh;
}



std::string input_error_message(const std::function<void()> &f)
{
  try
  {
    f();
  }
  catch (const granflow::InputError &e)
  {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}
} // namespace



TEST(FrictionRegistry, BuiltInLawsComeFirstAndTheTestLawAfterThem)
{
  const auto &laws = registered_friction_laws();
  ASSERT_EQ(laws.size(), 4u);
  EXPECT_EQ(laws[0].name, "constant");
  EXPECT_EQ(laws[1].name, "mu(I)");
  EXPECT_EQ(laws[2].name, "generalized");
  EXPECT_EQ(laws[3].name, "linear");
  EXPECT_EQ(FrictionLaw::available_names(),
            (std::vector<std::string>{"constant", "mu(I)", "generalized", "linear"}));
  EXPECT_TRUE(is_registered_friction_law("linear"));
  EXPECT_FALSE(is_registered_friction_law("nonlocal")); // a solver choice, not a law
}



// mu_o = 0.2, mu_inf = 0.5, I_o = 0.1: b = 3, so mu(I = 0.01) = 0.23 and mu(0.04) = 0.32.
TEST(FrictionRegistry, RegisteredLawIsSelectableFromTheParameterFile)
{
  const std::string        path = write_prm("registry_linear.prm",
                                     "subsection Rheology\n"
                                            "  set Model = linear\n"
                                            "  subsection Friction\n"
                                            "    set mu_o   = 0.2\n"
                                            "    set mu_inf = 0.5\n"
                                            "    set I_o    = 0.1\n"
                                            "  end\n"
                                            "end\n");
  const RheologyParameters rh   = parse_file(path);
  EXPECT_EQ(rh.model, "linear");
  EXPECT_FALSE(rh.is_nonlocal());
  const auto law = rh.create_friction_law();
  ASSERT_NE(law, nullptr);
  EXPECT_EQ(law->name(), "linear");

  DimensionlessNumbers n;
  n.I                    = 0.01;
  n.p_star               = 1e-4; // ignored by this law
  const FrictionResult r = law->evaluate(n);
  EXPECT_NEAR(r.mu, 0.23, 1e-15);
  EXPECT_NEAR(r.dmu_dI, 3.0, 1e-13);
  n.I = 0.04;
  EXPECT_NEAR(law->evaluate(n).mu, 0.32, 1e-15);

  // The same law through the shear viscosity the solver builds: eta_s = mu p / (2 gdot_reg).
  const ShearViscosity eta = rh.create_shear_viscosity();
  const auto           e   = eta.evaluate(1.0, 100.0);
  const double         mu  = 0.2 + 3.0 * e.numbers.I;
  EXPECT_GT(e.numbers.I, 0.0);
  EXPECT_NEAR(e.friction.mu, mu, 1e-15);
  EXPECT_NEAR(e.eta, mu * 100.0 / (2.0 * e.gdot_reg), 1e-12 * e.eta);

  // --set picks it too, over a file that selects another law.
  const std::string other =
      write_prm("registry_constant.prm", "subsection Rheology\n  set Model = constant\nend\n");
  EXPECT_EQ(parse_file(other).create_friction_law()->name(), "constant");
  EXPECT_EQ(parse_file(other, {"Rheology/Model=linear"}).create_friction_law()->name(), "linear");

  // Built-in laws are still reached by name and `nonlocal` still selects the fluidity model.
  const std::string nl =
      write_prm("registry_nonlocal.prm", "subsection Rheology\n  set Model = nonlocal\nend\n");
  const RheologyParameters rn = parse_file(nl);
  EXPECT_TRUE(rn.is_nonlocal());
  EXPECT_EQ(rn.create_friction_law()->name(), "mu(I)");
}



TEST(FrictionRegistry, UnknownNameIsAnInputErrorListingTheAllowedNames)
{
  const std::string path =
      write_prm("registry_bingham.prm", "subsection Rheology\n  set Model = Bingham\nend\n");
  for (const std::string &message :
       {input_error_message([&] { parse_file(path); }),
        input_error_message([&] { parse_file("", {"Rheology/Model=Bingham"}); })})
  {
    EXPECT_NE(message.find("Bingham"), std::string::npos) << message;
    EXPECT_NE(message.find("constant|mu(I)|generalized|linear|nonlocal"), std::string::npos)
        << message;
  }
  // The library call without the parameter file names the registered laws as well.
  try
  {
    create_friction_law("Bingham", FrictionCoefficients{}, FactorSwitches{});
    ADD_FAILURE() << "no exception";
  }
  catch (const std::invalid_argument &e)
  {
    EXPECT_NE(std::string(e.what()).find("constant, mu(I), generalized, linear"), std::string::npos)
        << e.what();
  }
}



TEST(FrictionRegistry, HelpTextComesFromTheRegistry)
{
  dealii::ParameterHandler prm;
  RheologyParameters::declare_parameters(prm);
  std::ostringstream out;
  granflow::print_documented_parameters(prm, out);
  // The help is wrapped into '#' comment lines; join them back into one paragraph per entry.
  const std::string help = std::regex_replace(out.str(), std::regex("\n *# "), " ");
  EXPECT_NE(help.find("'linear' (mu = mu_o + (mu_inf - mu_o) I / I_o, Eq. 2.14 for I << I_o)"),
            std::string::npos);
  EXPECT_NE(help.find("Friction law mu: 'constant' (mu = mu_o, rate independent), 'mu(I)' "
                      "(Eq. 2.14 only, Jop et al.), 'generalized' (Eq. 2.22: mu_I f_q f_p f_g "
                      "f_c, each factor switchable in 'Friction'), 'linear' ("),
            std::string::npos)
      << help;
  EXPECT_NE(help.find("or 'nonlocal' (nonlocal granular fluidity, see subsection 'Nonlocal')."),
            std::string::npos);
}



TEST(FrictionRegistry, RejectsNamesThatWouldBreakTheSelection)
{
  const auto f = [](const FrictionCoefficients &c, const FactorSwitches &)
  { return std::make_unique<ConstantFriction>(c.mu_o); };
  EXPECT_THROW(register_friction_law({"constant", "again", f}), std::logic_error);
  EXPECT_THROW(register_friction_law({"nonlocal", "reserved", f}), std::logic_error);
  EXPECT_THROW(register_friction_law({"a|b", "pattern separator", f}), std::logic_error);
  EXPECT_THROW(register_friction_law({"", "empty", f}), std::logic_error);
  EXPECT_THROW(register_friction_law({"no factory", "x", nullptr}), std::logic_error);
  EXPECT_EQ(registered_friction_laws().size(), 4u);
}
