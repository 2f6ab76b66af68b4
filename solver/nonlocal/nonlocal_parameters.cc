#include "solver/nonlocal/nonlocal_parameters.h"

#include "core/input_error.h"
#include "core/parameter_entries.h"
#include "core/parameter_helpers.h"

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <sstream>

namespace granflow::solver::nonlocal
{
namespace
{
const std::string section = "Nonlocal solver";

[[noreturn]] void out_of_range(const std::string &entry, const double value, const std::string &why)
{
  std::ostringstream msg;
  msg << "Parameter '" << section << "/" << entry << "' = " << value << " is out of range: " << why
      << ".";
  throw InputError(msg.str());
}
} // namespace



// Every entry once: declare_parameters and parse_parameters both run this list (found by
// argument-dependent lookup from core/parameter_entries.h).
template <class Entries>
static void entries(Entries &e, NonlocalSolverParameters &p)
{
  using namespace dealii::Patterns;
  e.enter(section);
  {
    e("Tolerance",
      p.tolerance,
      Double(0),
      "End of the iteration: both the momentum residual (interior / boundary "
      "reaction) and the fluidity residual (relative to its reaction term) below "
      "this value [-].");
    e("Stage tolerance",
      p.stage_tolerance,
      Double(0),
      "Same criterion for the intermediate stages of the friction-floor "
      "continuation [-].");
    e("Maximum iterations",
      p.max_iterations,
      Integer(1, 10000),
      "Coupled Newton steps per continuation stage.");
    e("Staggered iterations",
      p.staggered_iterations,
      Integer(0, 10000),
      "Decoupled steps (velocity with the fluidity frozen, then fluidity with "
      "the velocity frozen) before the coupled Newton iteration of the first "
      "stage.");
    e("Relaxation",
      p.relaxation,
      Double(0, 1),
      "Relaxation factor (step length) of the staggered steps, 0 < omega <= 1 "
      "[-].");
    e("Fluidity floor",
      p.fluidity_floor,
      Double(0),
      "g_min [1/s]: the flow rule uses the smooth max(g, g_min), which bounds "
      "the effective viscosity p/(2 g) where the material is static. Must be > "
      "0.");
    e("Friction floor",
      p.friction_floor,
      Double(0),
      "delta_0 [-]: xi = A d / sqrt(delta) with delta = sqrt((mu - mu_s)^2 + "
      "delta_0^2), which bounds the cooperativity length at mu = mu_s by A d / "
      "sqrt(delta_0). Must be > 0.");
    e("Continuation start friction floor",
      p.continuation_start,
      Double(0),
      "First friction floor of the continuation; the floor is multiplied by "
      "'Continuation factor' per stage down to 'Friction floor'. A value <= "
      "'Friction floor' disables the continuation.");
    e("Continuation factor",
      p.continuation_factor,
      Double(0, 1),
      "Ratio of successive friction floors, 0 < factor < 1 [-].");
    e("Strain rate floor",
      p.strain_rate_floor,
      Double(0),
      "gdot_0 [1/s] in mu = sqrt(gdot^2 + gdot_0^2)/g: keeps the derivative of "
      "gdot finite where the material is at rest. Keep it far below the creep "
      "rates of the static zone (1e-12). Must be > 0.");
    e("Pseudo time damping",
      p.pseudo_time_damping,
      Double(0),
      "Initial theta [-] of the pseudo-transient term theta/(A d)^2 added to "
      "the fluidity block of the Newton matrix (not to the residual, so the "
      "solution is unchanged); it shrinks with the residual (switched evolution "
      "relaxation) and grows after a cut step. 0 = plain Newton.");
    e("Exact Jacobian below",
      p.exact_jacobian_below,
      Double(0),
      "Residual ratio below which the Newton matrix includes the dependence of "
      "the cooperativity length xi on mu (quadratic convergence near the "
      "solution); above it xi is lagged, which keeps the fluidity block "
      "positive [-].");
    e("Amplitude continuation stages",
      p.amplitude_stages,
      Integer(0, 30),
      "n: the iteration solves for A 2^n, A 2^(n-1), ..., A, each stage from "
      "the previous one: a long cooperativity length smooths the fluidity, so "
      "the first stage is nearly Newtonian. 0 = directly A.");
    e("Minimum friction",
      p.minimum_friction,
      Double(0, 1),
      "mu_min [-] in mu = sqrt((gdot/g)^2 + mu_min^2): smooths the flow rule at "
      "gdot = 0 (the creeping static zone, where mu < mu_s anyway). Keep it far "
      "below mu_s.");
    e("Lumped reaction",
      p.lumped_reaction,
      Bool(),
      "Integrate the reaction term (g - g_loc)/xi^2 of the fluidity equation at "
      "the cell vertices (mass lumping): keeps the Q_1 fluidity positive where "
      "it decays steeply into the static zone.");
    e("Line search",
      p.line_search,
      Bool(),
      "Backtracking line search on the scaled residual norm (Armijo).");
    e("Minimum step length",
      p.min_step_length,
      Double(0, 1),
      "Smallest line-search step before the step is taken anyway [-].");
  }
  e.leave();
}



void NonlocalSolverParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<NonlocalSolverParameters>(prm);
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
  parse_entries(prm, *this);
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
