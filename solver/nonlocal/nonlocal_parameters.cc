#include "solver/nonlocal/nonlocal_parameters.h"

#include "core/input_error.h"

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <sstream>

namespace granflow::solver::nonlocal
{
namespace
{
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;

const std::string section = "Nonlocal solver";

std::string str(const double x)
{
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}

std::string str(const bool b)
{
  return b ? "true" : "false";
}

std::string str(const unsigned int n)
{
  return std::to_string(n);
}

[[noreturn]] void out_of_range(const std::string &entry, const double value, const std::string &why)
{
  std::ostringstream msg;
  msg << "Parameter '" << section << "/" << entry << "' = " << value << " is out of range: " << why
      << ".";
  throw InputError(msg.str());
}
} // namespace



void NonlocalSolverParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  const NonlocalSolverParameters d;
  prm.enter_subsection(section);
  {
    prm.declare_entry("Tolerance",
                      str(d.tolerance),
                      Double(0),
                      "End of the iteration: both the momentum residual (interior / boundary "
                      "reaction) and the fluidity residual (relative to its reaction term) below "
                      "this value [-].");
    prm.declare_entry("Stage tolerance",
                      str(d.stage_tolerance),
                      Double(0),
                      "Same criterion for the intermediate stages of the friction-floor "
                      "continuation [-].");
    prm.declare_entry("Maximum iterations",
                      str(d.max_iterations),
                      Integer(1, 10000),
                      "Coupled Newton steps per continuation stage.");
    prm.declare_entry("Staggered iterations",
                      str(d.staggered_iterations),
                      Integer(0, 10000),
                      "Decoupled steps (velocity with the fluidity frozen, then fluidity with "
                      "the velocity frozen) before the coupled Newton iteration of the first "
                      "stage.");
    prm.declare_entry("Relaxation",
                      str(d.relaxation),
                      Double(0, 1),
                      "Relaxation factor (step length) of the staggered steps, 0 < omega <= 1 "
                      "[-].");
    prm.declare_entry("Fluidity floor",
                      str(d.fluidity_floor),
                      Double(0),
                      "g_min [1/s]: the flow rule uses the smooth max(g, g_min), which bounds "
                      "the effective viscosity p/(2 g) where the material is static. Must be > "
                      "0.");
    prm.declare_entry("Friction floor",
                      str(d.friction_floor),
                      Double(0),
                      "delta_0 [-]: xi = A d / sqrt(delta) with delta = sqrt((mu - mu_s)^2 + "
                      "delta_0^2), which bounds the cooperativity length at mu = mu_s by A d / "
                      "sqrt(delta_0). Must be > 0.");
    prm.declare_entry("Continuation start friction floor",
                      str(d.continuation_start),
                      Double(0),
                      "First friction floor of the continuation; the floor is multiplied by "
                      "'Continuation factor' per stage down to 'Friction floor'. A value <= "
                      "'Friction floor' disables the continuation.");
    prm.declare_entry("Continuation factor",
                      str(d.continuation_factor),
                      Double(0, 1),
                      "Ratio of successive friction floors, 0 < factor < 1 [-].");
    prm.declare_entry("Strain rate floor",
                      str(d.strain_rate_floor),
                      Double(0),
                      "gdot_0 [1/s] in mu = sqrt(gdot^2 + gdot_0^2)/g: keeps the derivative of "
                      "gdot finite where the material is at rest. Keep it far below the creep "
                      "rates of the static zone (1e-12). Must be > 0.");
    prm.declare_entry("Pseudo time damping",
                      str(d.pseudo_time_damping),
                      Double(0),
                      "Initial theta [-] of the pseudo-transient term theta/(A d)^2 added to "
                      "the fluidity block of the Newton matrix (not to the residual, so the "
                      "solution is unchanged); it shrinks with the residual (switched evolution "
                      "relaxation) and grows after a cut step. 0 = plain Newton.");
    prm.declare_entry("Exact Jacobian below",
                      str(d.exact_jacobian_below),
                      Double(0),
                      "Residual ratio below which the Newton matrix includes the dependence of "
                      "the cooperativity length xi on mu (quadratic convergence near the "
                      "solution); above it xi is lagged, which keeps the fluidity block "
                      "positive [-].");
    prm.declare_entry("Amplitude continuation stages",
                      str(d.amplitude_stages),
                      Integer(0, 30),
                      "n: the iteration solves for A 2^n, A 2^(n-1), ..., A, each stage from "
                      "the previous one: a long cooperativity length smooths the fluidity, so "
                      "the first stage is nearly Newtonian. 0 = directly A.");
    prm.declare_entry("Minimum friction",
                      str(d.minimum_friction),
                      Double(0, 1),
                      "mu_min [-] in mu = sqrt((gdot/g)^2 + mu_min^2): smooths the flow rule at "
                      "gdot = 0 (the creeping static zone, where mu < mu_s anyway). Keep it far "
                      "below mu_s.");
    prm.declare_entry("Lumped reaction",
                      str(d.lumped_reaction),
                      Bool(),
                      "Integrate the reaction term (g - g_loc)/xi^2 of the fluidity equation at "
                      "the cell vertices (mass lumping): keeps the Q_1 fluidity positive where "
                      "it decays steeply into the static zone.");
    prm.declare_entry("Line search",
                      str(d.line_search),
                      Bool(),
                      "Backtracking line search on the scaled residual norm (Armijo).");
    prm.declare_entry("Minimum step length",
                      str(d.min_step_length),
                      Double(0, 1),
                      "Smallest line-search step before the step is taken anyway [-].");
  }
  prm.leave_subsection();
}



void NonlocalSolverParameters::parse_parameters(const dealii::ParameterHandler &prm)
{
  const std::vector<std::string> path{section};
  try
  {
    prm.get(path, "Tolerance");
  }
  catch (...)
  {
    // The subsection is not part of this parameter set: keep the defaults.
    validate();
    return;
  }
  tolerance            = prm.get_double(path, "Tolerance");
  stage_tolerance      = prm.get_double(path, "Stage tolerance");
  max_iterations       = prm.get_integer(path, "Maximum iterations");
  staggered_iterations = prm.get_integer(path, "Staggered iterations");
  relaxation           = prm.get_double(path, "Relaxation");
  fluidity_floor       = prm.get_double(path, "Fluidity floor");
  friction_floor       = prm.get_double(path, "Friction floor");
  continuation_start   = prm.get_double(path, "Continuation start friction floor");
  continuation_factor  = prm.get_double(path, "Continuation factor");
  strain_rate_floor    = prm.get_double(path, "Strain rate floor");
  pseudo_time_damping  = prm.get_double(path, "Pseudo time damping");
  exact_jacobian_below = prm.get_double(path, "Exact Jacobian below");
  amplitude_stages     = prm.get_integer(path, "Amplitude continuation stages");
  lumped_reaction      = prm.get_bool(path, "Lumped reaction");
  minimum_friction     = prm.get_double(path, "Minimum friction");
  line_search          = prm.get_bool(path, "Line search");
  min_step_length      = prm.get_double(path, "Minimum step length");
  validate();
}



void NonlocalSolverParameters::validate() const
{
  if (!(tolerance > 0.0))
    out_of_range("Tolerance", tolerance, "it must be > 0");
  if (!(stage_tolerance > 0.0))
    out_of_range("Stage tolerance", stage_tolerance, "it must be > 0");
  if (!(relaxation > 0.0 && relaxation <= 1.0))
    out_of_range("Relaxation", relaxation, "it must lie in (0, 1]");
  if (!(fluidity_floor > 0.0))
    out_of_range("Fluidity floor", fluidity_floor, "it must be > 0");
  if (!(friction_floor > 0.0))
    out_of_range("Friction floor", friction_floor, "it must be > 0");
  if (!(continuation_factor > 0.0 && continuation_factor < 1.0))
    out_of_range("Continuation factor", continuation_factor, "it must lie strictly in (0, 1)");
  if (!(strain_rate_floor > 0.0))
    out_of_range("Strain rate floor", strain_rate_floor, "it must be > 0");
  if (!(min_step_length > 0.0))
    out_of_range("Minimum step length", min_step_length, "it must be > 0");
}



std::vector<double> NonlocalSolverParameters::continuation_floors() const
{
  std::vector<double> floors;
  for (double f = continuation_start; f > friction_floor * (1.0 + 1e-12); f *= continuation_factor)
    floors.push_back(f);
  floors.push_back(friction_floor);
  return floors;
}


std::vector<std::pair<double, double>>
NonlocalSolverParameters::continuation_stages(const double A) const
{
  std::vector<std::pair<double, double>> stages;
  const double                           A_max = A * std::pow(2.0, amplitude_stages);
  for (const double f : continuation_floors())
    stages.emplace_back(A_max, f);
  for (unsigned int k = amplitude_stages; k-- > 0;)
    stages.emplace_back(A * std::pow(2.0, k), friction_floor);
  return stages;
}
} // namespace granflow::solver::nonlocal
