#pragma once

#include <string>
#include <utility>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace granflow::solver::nonlocal
{
/**
 * @brief `subsection Nonlocal solver`: the nonlinear iteration of the nonlocal granular fluidity
 * (NGF) solver and the floors that keep it finite. Used when Rheology/Model = nonlocal.
 */
struct NonlocalSolverParameters
{
  double       tolerance            = 1e-8;  ///< max of the two residual ratios at the end
  double       stage_tolerance      = 1e-5;  ///< same, for the intermediate continuation stages
  unsigned int max_iterations       = 60;    ///< Newton steps per continuation stage
  unsigned int staggered_iterations = 8;     ///< decoupled (staggered) steps before Newton
  double       relaxation           = 0.7;   ///< step length of the staggered steps
  double       fluidity_floor       = 1e-9;  ///< g_min [1/s] of the smooth max(g, g_min)
  double       friction_floor       = 1e-5;  ///< delta_0 in |mu - mu_s| -> sqrt(. ^2 + delta_0^2)
  double       continuation_start   = 1e-5;  ///< first friction floor of the continuation
  double       continuation_factor  = 0.1;   ///< ratio of successive friction floors
  double       strain_rate_floor    = 1e-12; ///< keeps d gdot / d u finite where gdot = 0 [1/s]
  unsigned int amplitude_stages     = 5;     ///< continuation A 2^k, k = stages..0
  double       pseudo_time_damping  = 1e-1;  ///< initial theta of the pseudo-time g-block term
  double       exact_jacobian_below = 1e-3;  ///< residual below which d xi/d mu enters the matrix
  bool         lumped_reaction      = false;
  double       minimum_friction =
      1e-3; ///< mu_min of the smoothed flow rule [-]  ///< fluidity reaction term at the vertices
  bool   line_search     = true;
  double min_step_length = 1e-3;

  /** @brief Declare `subsection Nonlocal solver` (entered and left here). */
  static void declare_parameters(dealii::ParameterHandler &prm);
  /**
   * @brief Read `subsection Nonlocal solver`; keeps the defaults if the subsection was not
   * declared in @p prm. Range checks throw granflow::InputError.
   */
  void parse_parameters(const dealii::ParameterHandler &prm);
  /** @brief The range checks of parse_parameters(). */
  void validate() const;
  /** @brief The friction floors of the continuation, from the start value to the final one. */
  std::vector<double> continuation_floors() const;
  /**
   * @brief The continuation stages (A, delta_0) for the target amplitude @p A: the friction
   * floors at the largest amplitude A 2^n, then A 2^(n-1), ..., A at the final floor.
   */
  std::vector<std::pair<double, double>> continuation_stages(double A) const;
};
} // namespace granflow::solver::nonlocal
