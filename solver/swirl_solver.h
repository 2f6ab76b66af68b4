#pragma once

#include "solver/discretization.h"

#include <deal.II/base/function.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/lac/vector.h>

#include <functional>
#include <set>

namespace granflow::solver
{
/**
 * @brief Swirl-only axisymmetric flow: the azimuthal velocity u_theta(r, z) on the r-z half plane
 * with u_r = u_z = 0, Eq. A.3 without inertia (which vanishes for pure swirl).
 *
 * Strong form: (1/r^2) d/dr (r^2 s_rt) + d/dz s_zt + f = 0 with s_rt = eta_s (du/dr - u/r),
 * s_zt = eta_s du/dz (s = 2 eta_s D). Weak form with the r weight of the axisymmetric volume:
 *   R(v) = int eta_s g(u) . g(v) r dr dz - int f v r dr dz,  g(u) = (du/dr - u/r, du/dz),
 * gdot = |g(u)| / 2 (Eq. 2.4, DESIGN 2). The Newton Jacobian adds
 *   int (d eta_s/d gdot) / (4 gdot) (g(u).g(du)) (g(u).g(v)) r,
 * symmetric; where shear thinning would make it indefinite the derivative term is damped
 * (Fraters et al. 2019), so CG + AMG applies. Boundaries without a prescribed u_theta are
 * traction free.
 *
 * The Cartesian variant is the planar analogue (linear split-bottom cell, thesis Fig. 6.1): the
 * out-of-plane velocity v_y(x, z) of a cell periodic in y, div(eta_s grad v_y) = f, i.e. the same
 * weak form with g(u) = grad u and weight 1; gdot = |grad v_y| / 2. "Torques" are then the
 * forces per unit length in y [N/m] on the prescribed boundaries.
 */
class SwirlSolver : public LocalRheologyDiscretization<LA::MPI::Vector, LA::MPI::SparseMatrix>
{
public:
  /** @brief Points of the half plane: (r, z) with the r weight, or planar (x, z). */
  enum class CoordinateSystem
  {
    axisymmetric, ///< u_theta(r, z), integrals r-weighted, hoop term -u/r
    cartesian     ///< v_y(x, z), periodic in y, plain integrals
  };

  /** @brief Fills an empty triangulation with the mesh of the cell (boundary ids set). */
  using MeshGenerator = solver::MeshGenerator;


  /** @brief A solver on @p communicator; call make_mesh() (or use triangulation()) and solve(). */
  SwirlSolver(MPI_Comm                         communicator,
              const CellGeometry              &geometry,
              const MeshParameters            &mesh,
              const NonlinearSolverParameters &nonlinear,
              const LinearSolverParameters    &linear,
              bool                             quiet);

  /**
   * @brief A solver in @p coordinates whose mesh comes from @p mesh_generator (the Cartesian
   * cell, or a ring cell meshed elsewhere); Mesh/Velocity degree from @p mesh.
   */
  SwirlSolver(MPI_Comm                         communicator,
              CoordinateSystem                 coordinates,
              MeshGenerator                    mesh_generator,
              const MeshParameters            &mesh,
              const NonlinearSolverParameters &nonlinear,
              const LinearSolverParameters    &linear,
              bool                             quiet);

  /** @brief Prescribe u_theta = @p velocity(r, z) on the boundaries @p ids (others traction free).
   */
  void set_boundary_velocity(std::function<double(const dealii::Point<2> &)> velocity,
                             const std::set<dealii::types::boundary_id>     &ids);

  /** @brief The rheology pressure p(z) [Pa] (lithostatic). */
  void set_pressure(std::function<double(double z)> pressure);

  /** @brief A body force f_theta(r, z) per volume [N/m^3] (manufactured solutions). */
  void set_body_force(std::function<double(const dealii::Point<2> &)> force);

  /**
   * @brief Refine and coarsen by the cell-wise @p indicator (one entry per active cell, the
   * locally owned ones set) as @p refinement says ('Strategy', fractions, 'Maximum level'),
   * transfer the present solution onto the new mesh (parallel::distributed::SolutionTransfer)
   * and impose the boundary values and hanging-node constraints on it, so that solve(true)
   * starts Newton there. Collective.
   */
  void refine_adaptively(const dealii::Vector<float>        &indicator,
                         const AdaptiveRefinementParameters &refinement);

  /** @brief Distribute DoFs, build constraints, sparsity, vectors (after any mesh change). */
  void setup() override;

  /**
   * @brief Solve: Newtonian start, Picard steps, then Newton with line search for each stage of
   * the strain-rate-floor continuation. With @p warm_start the present solution is the initial
   * guess and only the final stage is run.
   * @throws ComputationError naming the criterion that failed and what to try.
   */
  SolveStatistics solve(bool warm_start = false);

  /**
   * @brief Torques on the rotating and static boundaries of the present solution [N m]; in
   * Cartesian coordinates the forces per unit length in y on them [N/m].
   */
  Torques torques() const;

  /** @brief Which coordinates the solver works in. */
  CoordinateSystem coordinate_system() const { return coordinates; }

  /**
   * @brief L2 norm of u_theta - @p exact (r-weighted: the axisymmetric volume / 2 pi; plain
   * in Cartesian coordinates), over the cells whose centre satisfies @p region (all if empty).
   */
  double l2_error(const dealii::Function<2>                           &exact,
                  const std::function<bool(const dealii::Point<2> &)> &region) const;

  /** @brief L2 norm of u_theta - @p exact over the whole cell (see above). */
  double l2_error(const dealii::Function<2> &exact) const;

  /**
   * @brief Relative difference between the assembled Jacobian applied to a fixed pseudo-random
   * direction and the central finite difference of the residual, at the present solution with
   * the strain-rate floor @p floor.
   */
  double jacobian_check(double floor, double epsilon) const;

  /** @brief Called with (x, u_theta, gdot, JxW) at every locally owned quadrature point. */
  using QuadraturePointVisitor =
      std::function<void(const dealii::Point<2> &, double, double, double)>;
  /** @brief Visit all locally owned quadrature points of the present solution. */
  void for_each_quadrature_point(const QuadraturePointVisitor &visit) const;

  /** @brief The rheology pressure at height @p z. */
  double pressure(double z) const { return pressure_function(z); }

private:
  /** @brief Residual (interior into @p rhs as -R, all into @p full) and optionally the matrix. */
  void assemble(const LA::MPI::Vector &evaluation_point,
                double                 floor,
                Linearization          linearization,
                bool                   assemble_matrix,
                LA::MPI::Vector       &rhs,
                LA::MPI::Vector       &full) const override;

  /** @brief Solve system_matrix x = b (CG + AMG or direct); returns iterations. */
  unsigned int solve_linear(LA::MPI::Vector       &x,
                            const LA::MPI::Vector &b,
                            double                 forcing,
                            double                 absolute_tolerance) override;

  LA::MPI::Vector owned_vector() const override
  {
    return LA::MPI::Vector(locally_owned, mpi_communicator);
  }
  LA::MPI::Vector ghosted_vector() const override
  {
    return LA::MPI::Vector(locally_owned, locally_relevant, mpi_communicator);
  }

  /** @brief Volume weight of the half plane at @p x: r (axisymmetric) or 1. */
  double volume_weight(const dealii::Point<2> &x) const;

  /** @brief g(u) of the weak form: (du/dr - u/r, du/dz), or grad u (Cartesian). */
  dealii::Tensor<1, 2>
  shear_vector(const dealii::Point<2> &x, double u, const dealii::Tensor<1, 2> &grad) const;

  CoordinateSystem                                coordinates = CoordinateSystem::axisymmetric;
  dealii::FE_Q<2>                                 fe;
  std::function<double(const dealii::Point<2> &)> body_force;
};
} // namespace granflow::solver
