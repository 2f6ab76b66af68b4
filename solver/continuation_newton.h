#pragma once

#include "solver/flow_solver.h"
#include "solver/reactions.h"
#include "solver/solver_parameters.h"

#include "core/input_error.h"

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/vector_operation.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace granflow::solver
{
/** @brief How one assembly linearizes the momentum balance. */
enum class Linearization
{
  newtonian, ///< eta = 1 (and no inertia): the linear start
  picard,    ///< eta (and the convecting velocity) frozen at the evaluation point
  newton     ///< the full Jacobian
};



/**
 * @brief What the continuation-Newton driver solve_continuation() needs of a discretization: a
 * residual (interior part into @p rhs as -R, every DoF into @p full for the reactions), the
 * linear solve of one step, and the vectors and constraints of step-57's Newton scheme (nonzero
 * constraints for the first iterate, zero constraints for updates).
 */
template <typename VectorType>
class NewtonSystem
{
public:
  virtual ~NewtonSystem() = default;

  /** @brief Residual at @p evaluation_point for the strain-rate floor @p floor, and optionally
   * the matrix of @p linearization. */
  virtual void assemble(const VectorType &evaluation_point,
                        double            floor,
                        Linearization     linearization,
                        bool              assemble_matrix,
                        VectorType       &rhs,
                        VectorType       &full) const = 0;

  /**
   * @brief Solve the assembled matrix x = @p b to the Eisenstat-Walker tolerance of @p forcing
   * (the residual ratio), never below @p absolute_tolerance; returns the linear iterations.
   * @throws ComputationError if the linear solver fails.
   */
  virtual unsigned int
  solve_linear(VectorType &x, const VectorType &b, double forcing, double absolute_tolerance) = 0;

  /** @brief y = (assembled matrix) x. */
  virtual void apply_matrix(VectorType &y, const VectorType &x) const = 0;

  /** @brief A vector of the locally owned DoFs (no ghosts). */
  virtual VectorType owned_vector() const = 0;

  /** @brief A vector of the locally owned DoFs with ghosts (an evaluation point). */
  virtual VectorType ghosted_vector() const = 0;

  /** @brief The locally owned DoFs. */
  virtual const dealii::IndexSet &owned_dofs() const = 0;

  /** @brief The DoFs with a prescribed velocity (their residual entries are reactions). */
  virtual const dealii::IndexSet &prescribed_dofs() const = 0;

  /** @brief Hanging-node and boundary-value constraints (the first iterate). */
  virtual const dealii::AffineConstraints<double> &nonzero_constraints() const = 0;

  /** @brief Hanging-node and homogeneous boundary constraints (updates). */
  virtual const dealii::AffineConstraints<double> &zero_constraints() const = 0;

  /** @brief The communicator of the vectors. */
  virtual MPI_Comm communicator() const = 0;
};



/**
 * @brief The state the driver advances: the present iterate (ghosted), the assembled residuals
 * and the last update (owned).
 */
template <typename VectorType>
struct NewtonState
{
  VectorType &present_solution;
  VectorType &system_rhs;
  VectorType &full_residual;
  VectorType &newton_update;
  bool       &have_solution;
};



/** @brief How the two discretizations differ in the driver. */
struct ContinuationOptions
{
  /** @brief Named in the error message, e.g. "Newton" or "Newton (full mode)". */
  std::string name = "Newton";
  /**
   * @brief The linear solve of a step need not go below this fraction of the stage criterion
   * in units of the reactions (0: no absolute floor, the relative tolerance alone).
   */
  double absolute_tolerance_fraction = 0.0;
  /**
   * @brief Stop a stage as soon as the residual is not finite (true), or take (and log) that
   * step first (false).
   */
  bool stop_before_non_finite_step = false;
};



/** @brief ||interior residual|| / ||reactions||: the Newton criterion of both discretizations. */
template <typename VectorType>
double residual_ratio(const NewtonSystem<VectorType> &system,
                      const VectorType               &rhs,
                      const VectorType               &full)
{
  double reaction2 = 0.0;
  for (const auto i : system.prescribed_dofs())
    if (system.owned_dofs().is_element(i))
      reaction2 += full(i) * full(i);
  reaction2 = dealii::Utilities::MPI::sum(reaction2, system.communicator());
  return rhs.l2_norm() / (reaction2 > 0.0 ? std::sqrt(reaction2) : 1.0);
}



/** @brief One line of the iteration log on @p out (rank 0). */
inline void print_iteration(const dealii::ConditionalOStream &out, const IterationRecord &rec)
{
  out << "  stage " << rec.stage << "  gdot_0 " << std::setw(9) << std::setprecision(3)
      << rec.strain_rate_floor << "  " << std::setw(9) << rec.kind << " " << std::setw(3)
      << rec.iteration << "  residual " << std::setw(10) << std::setprecision(4) << rec.residual
      << "  step " << std::setw(6) << rec.step_length << "  linear " << std::setw(4)
      << rec.linear_iterations << "  t " << std::setprecision(3) << rec.time << " s" << std::endl;
}



/**
 * @brief The nonlinear solve of the local-rheology discretizations: a Newtonian start, Picard
 * steps, then Newton with a backtracking (Armijo) line search for each stage of the
 * strain-rate-floor continuation from 'Continuation start floor' down to @p final_floor. With
 * @p warm_start the present solution is the initial guess and only the final stage is run.
 * Every step is recorded into @p stats and printed on @p out.
 * @throws ComputationError naming the criterion that failed and what to try.
 */
template <typename VectorType>
void solve_continuation(NewtonSystem<VectorType>         &system,
                        NewtonState<VectorType>           state,
                        const NonlinearSolverParameters  &nonlinear,
                        const double                      final_floor,
                        const bool                        warm_start,
                        const ContinuationOptions        &options,
                        const dealii::ConditionalOStream &out,
                        SolveStatistics                  &stats)
{
  dealii::Timer timer;
  VectorType    owned            = system.owned_vector();
  VectorType    evaluation_point = system.ghosted_vector();
  VectorType    trial_rhs = system.owned_vector(), trial_full = system.owned_vector();

  auto log = [&](const IterationRecord &rec)
  {
    stats.history.push_back(rec);
    print_iteration(out, rec);
  };

  // Strain-rate floors of the continuation, from the start value down to the requested one.
  std::vector<double> floors;
  if (!warm_start)
    for (double f = nonlinear.continuation_start_floor; f > final_floor * (1.0 + 1e-12);
         f *= nonlinear.continuation_factor)
      floors.push_back(f);
  floors.push_back(final_floor);

  if (!warm_start || !state.have_solution)
  {
    // Newtonian start (eta = 1): one linear solve from the lifted boundary values.
    owned = 0.0;
    system.nonzero_constraints().distribute(owned);
    state.present_solution = owned;
    system.assemble(state.present_solution,
                    floors.front(),
                    Linearization::newtonian,
                    true,
                    state.system_rhs,
                    state.full_residual);
    const unsigned int its = system.solve_linear(state.newton_update, state.system_rhs, 0.0, 0.0);
    owned.add(1.0, state.newton_update);
    system.nonzero_constraints().distribute(owned);
    state.present_solution = owned;
    stats.total_linear_iterations += its;
    log({0, floors.front(), 0, "newtonian", 0.0, 1.0, its, timer.wall_time()});
  }

  double ratio        = 0.0;
  double update_ratio = 0.0;
  for (unsigned int stage = 0; stage < floors.size(); ++stage)
  {
    const double       floor     = floors[stage];
    const bool         last      = stage + 1 == floors.size();
    const double       tolerance = last ? nonlinear.tolerance : nonlinear.stage_tolerance;
    const unsigned int n_picard  = (stage == 0 && !warm_start) ? nonlinear.picard_iterations : 0;
    bool               stage_converged = false;
    for (unsigned int it = 0; it <= n_picard + nonlinear.max_iterations; ++it)
    {
      const bool picard = it < n_picard;
      system.assemble(state.present_solution,
                      floor,
                      picard ? Linearization::picard : Linearization::newton,
                      true,
                      state.system_rhs,
                      state.full_residual);
      ratio = residual_ratio(system, state.system_rhs, state.full_residual);
      if (!picard && ratio < tolerance)
      {
        stage_converged = true;
        log({stage, floor, it, "converged", ratio, 0.0, 0, timer.wall_time()});
        break;
      }
      if (it == n_picard + nonlinear.max_iterations ||
          (options.stop_before_non_finite_step && !std::isfinite(ratio)))
        break;
      // The step only has to bring the residual below the stage criterion: optionally ask for
      // a fraction of it in units of the boundary reactions (ratio = ||R|| / ||reactions||).
      double absolute = 0.0;
      if (options.absolute_tolerance_fraction > 0.0)
      {
        const double reactions = ratio > 0.0 ? state.system_rhs.l2_norm() / ratio : 0.0;
        absolute               = options.absolute_tolerance_fraction * tolerance * reactions;
      }
      const unsigned int its =
          system.solve_linear(state.newton_update, state.system_rhs, ratio, absolute);
      stats.total_linear_iterations += its;

      // ||dx|| / ||x|| of the full Newton update, for the step criterion below.
      owned                      = state.present_solution;
      const double solution_norm = owned.l2_norm();
      update_ratio = solution_norm > 0.0 ? state.newton_update.l2_norm() / solution_norm
                                         : std::numeric_limits<double>::infinity();

      // Backtracking line search on the interior residual (Armijo).
      const double norm0   = state.system_rhs.l2_norm();
      double       alpha   = 1.0;
      bool         descent = true;
      while (true)
      {
        owned = state.present_solution;
        owned.add(alpha, state.newton_update);
        evaluation_point = owned;
        if (!nonlinear.line_search)
          break;
        system.assemble(
            evaluation_point, floor, Linearization::newton, false, trial_rhs, trial_full);
        const double norm = trial_rhs.l2_norm();
        if (std::isfinite(norm) && norm <= (1.0 - 1e-4 * alpha) * norm0)
          break;
        if (alpha * 0.5 < nonlinear.min_step_length)
        {
          descent = false;
          break;
        }
        alpha *= 0.5;
      }
      // At the round-off floor of the residual the Newton direction is noise and no step
      // decreases ||R||: the iterate is then accepted if the full update is below 'Step
      // tolerance' of the solution (the relative step criterion of PETSc's SNES, stol) and
      // the residual is within 'Step tolerance residual factor' of the criterion.
      if (!picard && !descent && update_ratio < nonlinear.step_tolerance &&
          ratio < nonlinear.step_residual_factor * tolerance)
      {
        stage_converged = true;
        ++stats.step_converged_stages;
        log({stage, floor, it, "converged_step", ratio, 0.0, its, timer.wall_time()});
        break;
      }
      state.present_solution = evaluation_point;
      if (picard)
        ++stats.picard_iterations;
      else
        ++stats.newton_iterations;
      log({stage, floor, it, picard ? "picard" : "newton", ratio, alpha, its, timer.wall_time()});
      if (!std::isfinite(ratio))
        break;
    }
    ++stats.stages;
    if (!stage_converged)
    {
      std::ostringstream msg;
      msg << options.name << " did not converge in continuation stage " << stage
          << " (strain-rate floor " << floor << " 1/s): residual ratio " << ratio << " after "
          << nonlinear.max_iterations << " iterations, criterion 'Nonlinear solver/"
          << (last ? "Tolerance" : "Stage tolerance") << "' = " << tolerance
          << "; the last Newton update was " << update_ratio
          << " of the solution ('Nonlinear solver/Step tolerance' = " << nonlinear.step_tolerance
          << ")"
          << ". Try more 'Nonlinear solver/Maximum iterations', a gentler 'Continuation "
             "factor' (closer to 1), more 'Picard iterations', or a larger "
             "'Rheology/Regularization/Strain rate floor'.";
      stats.final_residual = ratio;
      state.have_solution  = false;
      throw ComputationError(msg.str());
    }
  }
  stats.converged      = true;
  stats.final_residual = ratio;
  state.have_solution  = true;
}



/** @brief Set the entries of DoFs constrained by the zero constraints to 0. */
template <typename VectorType>
void zero_constrained_entries(const NewtonSystem<VectorType> &system, VectorType &v)
{
  for (const auto i : system.owned_dofs())
    if (system.zero_constraints().is_constrained(i))
      v(i) = 0.0;
  v.compress(dealii::VectorOperation::insert);
}



/**
 * @brief Relative difference between the assembled Newton matrix applied to a fixed
 * pseudo-random direction (zero at constrained DoFs, conforming at hanging nodes) and the
 * central finite difference of the residual at @p point with the strain-rate floor @p floor;
 * the step is @p epsilon times @p scale (the size of the velocity unknowns).
 */
template <typename VectorType>
double jacobian_check(const NewtonSystem<VectorType> &system,
                      const VectorType               &point,
                      const double                    floor,
                      const double                    epsilon,
                      const double                    scale)
{
  VectorType rhs = system.owned_vector(), full = system.owned_vector();
  system.assemble(point, floor, Linearization::newton, true, rhs, full);

  VectorType direction = system.owned_vector();
  for (const auto i : system.owned_dofs())
    direction(i) = std::sin(1.0 + 0.7 * static_cast<double>(i));
  direction.compress(dealii::VectorOperation::insert);
  system.zero_constraints().distribute(direction);

  VectorType jd = system.owned_vector();
  system.apply_matrix(jd, direction);
  zero_constrained_entries(system, jd);

  VectorType   owned = system.owned_vector(), shifted = system.ghosted_vector();
  VectorType   r_plus = system.owned_vector(), r_minus = system.owned_vector();
  const double h = epsilon * std::max(scale, 1e-300);
  owned          = point;
  owned.add(h, direction);
  shifted = owned;
  system.assemble(shifted, floor, Linearization::newton, false, r_plus, full);
  owned = point;
  owned.add(-h, direction);
  shifted = owned;
  system.assemble(shifted, floor, Linearization::newton, false, r_minus, full);
  // rhs vectors hold -R: J d = -(rhs(u + h d) - rhs(u - h d)) / (2 h).
  VectorType fd = system.owned_vector();
  fd            = r_minus;
  fd.add(-1.0, r_plus);
  fd *= 1.0 / (2.0 * h);
  zero_constrained_entries(system, fd);
  const double norm = jd.l2_norm();
  fd.add(-1.0, jd);
  return fd.l2_norm() / std::max(norm, 1e-300);
}



} // namespace granflow::solver
