#pragma once

#include "solver/discretization.h"
#include "solver/nonlocal/fluidity_model.h"
#include "solver/nonlocal/nonlocal_parameters.h"

#include <deal.II/base/timer.h>
#include <deal.II/fe/fe_system.h>

#include <array>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace granflow::solver::nonlocal
{
/** @brief Which geometry the r-z (or x-y) plane describes. */
enum class Geometry
{
  axisymmetric, ///< swirl u_theta(r, z): G = (du/dr - u/r, du/dz), integrals with weight r
  planar        ///< anti-plane shear u(x, y): G = grad u, weight 1 (planar verification)
};



/** @brief One line of convergence.csv of the nonlocal solver. */
struct NonlocalIteration
{
  unsigned int stage          = 0;   ///< continuation stage
  double       friction_floor = 0.0; ///< delta_0 of the stage
  double       amplitude      = 0.0; ///< A of the stage
  unsigned int iteration      = 0;
  std::string  kind;              ///< "start", "staggered", "newton", "converged"
  double       residual_u  = 0.0; ///< momentum residual ratio before the step
  double       residual_g  = 0.0; ///< fluidity residual ratio before the step
  double       step_length = 0.0;
  double       time        = 0.0; ///< wall time since the start [s]
  double       damping     = 0.0; ///< pseudo-time damping theta after the step
};



/** @brief What one nonlocal solve did. */
struct NonlocalStatistics
{
  bool                           converged            = false;
  unsigned int                   newton_iterations    = 0;
  unsigned int                   staggered_iterations = 0;
  unsigned int                   stages               = 0;
  double                         final_residual       = 0.0;
  std::vector<NonlocalIteration> history;
};



/**
 * @brief Steady nonlocal granular fluidity (NGF) for a swirl (or anti-plane) velocity u and the
 * fluidity g on one mesh, Q_k x Q_k, both unknowns coupled in one Newton system:
 *
 *   momentum  int eta G(u) . G(v) r = 0,              eta = p / (2 g)  (s = 2 eta D, gdot = g mu)
 *   fluidity  int grad g . grad w r + int F w r = 0,  F = (g - g_loc(mu, p)) / xi(mu)^2,
 *             mu = gdot / g (the flow rule), gdot = |G(u)|/2 (Eq. 2.4),
 *
 * i.e. xi^2 lap g = g - g_loc (axisymmetric Laplacian with the r weight) with n . grad g = 0 on
 * all boundaries (natural). u is prescribed on the given boundaries, traction free elsewhere.
 * Solution: staggered (block Gauss-Seidel, relaxed) steps, then coupled Newton with backtracking
 * line search and the exact Jacobian, for each stage of a continuation in the friction floor
 * delta_0; sparse direct linear solves (the Jacobian is nonsymmetric).
 */
class NonlocalSolver : public Discretization
{
public:
  NonlocalSolver(MPI_Comm                        communicator,
                 Geometry                        geometry,
                 unsigned int                    degree,
                 const FluidityModel            &model,
                 const NonlocalSolverParameters &parameters,
                 bool                            quiet,
                 MeshParameters::Partitioner     partitioner = MeshParameters::Partitioner::p4est);

  /** @brief Fill the mesh with @p generator's (either partitioner; before setup()). */
  void make_mesh(const MeshGenerator &generator)
  {
    fill_distributed_triangulation(*tria, generator);
  }

  /** @brief Prescribe u = @p velocity(x) on the boundaries @p ids. */
  void set_boundary_velocity(std::function<double(const dealii::Point<2> &)> velocity,
                             const std::set<dealii::types::boundary_id>     &ids);
  /** @brief The rheology pressure p(x) [Pa]. */
  void set_pressure(std::function<double(const dealii::Point<2> &)> pressure);

  /** @brief Distribute DoFs and build constraints and the matrix (after the mesh is made). */
  void setup();

  /**
   * @brief Solve from a Newtonian velocity and the local fluidity of it.
   * @throws ComputationError if a stage does not converge (statistics in solve_history()).
   */
  NonlocalStatistics        solve();
  const NonlocalStatistics &solve_history() const { return stats; }

  /**
   * @brief Torques [N m] for the full 2 pi cell (axisymmetric): from the boundary reactions of
   * the momentum residual and from the face integral 2 pi int r^2 s_theta_n dl.
   */
  Torques torques() const;

  /** @brief u and g as scalar Q_k fields (ghosted) of @p scalar_dofs (set up here). */
  void
  extract_fields(dealii::DoFHandler<2> &scalar_dofs, LA::MPI::Vector &u, LA::MPI::Vector &g) const;

  /**
   * @brief Relative difference between the Newton matrix applied to a fixed direction and the
   * central difference of the residual, at the present solution (no damping), separately for
   * the momentum and the fluidity rows.
   */
  std::pair<double, double> jacobian_check(double epsilon);

  /** @brief Start values (Newtonian velocity, uniform local fluidity) without solving. */
  void set_initial_guess() { initial_guess(); }

  /**
   * @brief Start from a velocity field @p u of @p scalar_dofs (a Q_k field on the same mesh,
   * e.g. the local swirl solution): u is copied, g set to the local fluidity gdot / mu_loc of
   * it at the nodes, with gdot regularized by @p strain_rate_floor as in the local solve.
   * solve() then starts from here.
   */
  void set_initial_state(const dealii::DoFHandler<2> &scalar_dofs,
                         const LA::MPI::Vector       &u,
                         double                       strain_rate_floor);

  const LA::MPI::Vector &solution() const { return present_solution; }
  const FluidityModel   &model() const { return fluidity; }
  double                 pressure(const dealii::Point<2> &x) const { return pressure_function(x); }
  Geometry               geometry() const { return geom; }

private:
  enum class Linearization
  {
    staggered_u, ///< momentum block only (g frozen)
    staggered_g, ///< fluidity block only (u frozen)
    newton       ///< full Jacobian
  };

  /** @brief -R into @p rhs (constrained), R into @p full (hanging only), scales, matrix. */
  void assemble(const LA::MPI::Vector &point,
                Linearization          linearization,
                bool                   assemble_matrix,
                LA::MPI::Vector       &rhs,
                LA::MPI::Vector       &full,
                LA::MPI::Vector       *scale) const;
  /** @brief Norms of an assembled residual: interior u, reaction u, g, g scale. */
  std::array<double, 4> residual_norms(const LA::MPI::Vector &rhs,
                                       const LA::MPI::Vector &full,
                                       const LA::MPI::Vector &scale) const;
  void                  solve_linear(LA::MPI::Vector &x, const LA::MPI::Vector &b);
  void                  initial_guess();
  /** @brief g = max(g, g_min) at every fluidity DoF of @p v (owned, not ghosted). */
  void project_positive(LA::MPI::Vector &v) const;
  void
  run_stage(unsigned int stage, double amplitude, double floor, bool last, dealii::Timer &timer);

  Geometry                 geom;
  FluidityModel            fluidity;
  NonlocalSolverParameters prm;
  dealii::FESystem<2>      fe;

  std::function<double(const dealii::Point<2> &)> pressure_function;
  dealii::IndexSet                                u_dofs;

  LA::MPI::SparseMatrix system_matrix;
  LA::MPI::Vector       present_solution; // ghosted
  LA::MPI::Vector       system_rhs, full_residual, residual_scale, update;
  NonlocalStatistics    stats;
  double                damping            = 0.0; ///< pseudo-time term theta/(A d)^2 in the g-block
  bool                  exact_jacobian     = false; ///< include d xi / d mu in the matrix
  bool                  have_initial_state = false;
};
} // namespace granflow::solver::nonlocal
