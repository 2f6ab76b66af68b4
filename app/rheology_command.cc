// `granflow rheology`: evaluate the generalized rheology at one state and print every factor.
#include "app/commands.h"

#include "core/input_error.h"
#include "rheology/rheology_parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

namespace granflow::app
{
namespace
{
struct RheologyInputs
{
  std::optional<double> I, p_star, pg_star, Bo;
  std::optional<double> gdot, pressure;
  std::optional<double> rotation_frequency; ///< f [rev/s] of the creep rate law
};



void print_value(const std::string &name, const double value)
{
  std::cout << name << " = " << std::setprecision(12) << value << "\n";
}



void require_valid(const std::optional<double> &value, const std::string &option, bool positive)
{
  if (!value)
    return;
  const double x = *value;
  if (!std::isfinite(x) || x < 0.0 || (positive && x == 0.0))
  {
    std::ostringstream msg;
    msg << "option " << option << " = " << x << " is invalid: it must be a finite number "
        << (positive ? "> 0." : ">= 0.");
    throw InputError(msg.str());
  }
}



void run_rheology(const ParameterOptions &options, const RheologyInputs &in)
{
  dealii::ParameterHandler prm;
  if (!prepare_parameters(options, prm, rheology::RheologyParameters::declare_parameters))
    return;
  rheology::RheologyParameters parameters;
  parameters.parse_parameters(prm);
  if (in.rotation_frequency)
  {
    require_valid(in.rotation_frequency, "--rotation-frequency", true);
    parameters.set_imposed_rotation_rate(2.0 * M_PI * *in.rotation_frequency);
  }

  const bool dimensionless = in.I || in.p_star || in.pg_star || in.Bo;
  const bool dimensional   = in.gdot || in.pressure;
  if (dimensionless == dimensional)
    throw InputError("give either the dimensionless state (--I, --p-star, --pg-star, --Bo) or "
                     "the dimensional one (--gdot, --pressure), not both and not neither.");

  rheology::DimensionlessNumbers numbers;
  if (dimensionless)
  {
    if (!(in.I && in.p_star && in.pg_star && in.Bo))
      throw InputError("the dimensionless state needs all four of --I, --p-star, --pg-star, --Bo.");
    require_valid(in.I, "--I", false);
    require_valid(in.p_star, "--p-star", false);
    require_valid(in.pg_star, "--pg-star", false);
    require_valid(in.Bo, "--Bo", false);
    numbers = {*in.I, *in.p_star, *in.pg_star, *in.Bo};
  }
  else
  {
    if (!(in.gdot && in.pressure))
      throw InputError("the dimensional state needs both --gdot [1/s] and --pressure [Pa].");
    require_valid(in.gdot, "--gdot", false);
    require_valid(in.pressure, "--pressure", true);
    numbers = rheology::dimensionless_numbers(parameters.material, *in.gdot, *in.pressure).value;
  }

  const auto law = parameters.create_friction_law();
  const auto f   = law->evaluate(numbers);
  const auto phi = rheology::volume_fraction(parameters.volume_fraction_coefficients, numbers);

  print_value("mu", f.mu);
  print_value("mu_I", f.mu_I);
  print_value("f_q", f.f_q);
  print_value("f_p", f.f_p);
  print_value("f_g", f.f_g);
  print_value("f_c", f.f_c);
  print_value("phi", phi.phi);
  print_value("dmu_dI", f.dmu_dI);
  print_value("dmu_dp_star", f.dmu_dp_star);
  print_value("dmu_dpg_star", f.dmu_dpg_star);
  print_value("dmu_dBo", f.dmu_dBo);
  if (dimensional)
  {
    print_value("I", numbers.I);
    print_value("p_star", numbers.p_star);
    print_value("pg_star", numbers.pg_star);
    print_value("Bo", numbers.Bo);
    const auto viscosity = parameters.create_shear_viscosity().evaluate(*in.gdot, *in.pressure);
    // eta_s of the regularized law (DESIGN 2 convention s = 2 eta_s D)
    print_value("eta_s", viscosity.eta);
    print_value("deta_dgdot", viscosity.deta_dgdot);
    print_value("deta_dp", viscosity.deta_dp);
    print_value("cohesion", law->cohesion(numbers, parameters.material));
  }
  // the creep inertial number f_q used (Eq. 2.17; I_star (Omega/Omega_ref)^n with a rate law)
  print_value("I_star_eff", parameters.effective_friction().I_star);
}
} // namespace



void add_rheology_command(CLI::App &app)
{
  const auto [command, options] = add_parameter_command(
      app,
      "rheology",
      "Evaluate the friction law mu(I, p*, p_g*, Bo), its factors, the volume fraction phi and "
      "(for a dimensional state) eta_s. Prints one 'name = value' per line.",
      /*file_required=*/false);
  auto inputs = std::make_shared<RheologyInputs>();
  command->add_option("--I", inputs->I, "Inertial number I [-]");
  command->add_option("--p-star", inputs->p_star, "Softness p* = p d / k [-]");
  command->add_option("--pg-star", inputs->pg_star, "Gravity-scaled pressure p_g* [-]");
  command->add_option("--Bo", inputs->Bo, "Local Bond number Bo [-]");
  command->add_option("--gdot", inputs->gdot, "Strain rate gdot = sqrt(D:D/2) [1/s]");
  command->add_option("--pressure", inputs->pressure, "Pressure p [Pa]");
  command->add_option("--rotation-frequency",
                      inputs->rotation_frequency,
                      "Rotation frequency f [rev/s] of the run: Omega = 2 pi f for the creep "
                      "rate law (Rheology/Friction/Creep rate exponent != 0 needs it)");
  command->callback([options = options, inputs]() { run_rheology(*options, *inputs); });
}
} // namespace granflow::app
