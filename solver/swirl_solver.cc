#include "solver/swirl_solver.h"

#include "core/input_error.h"
#include "solver/direct_solve.h"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <tuple>

namespace granflow::solver
{
using namespace dealii;

SwirlSolver::SwirlSolver(MPI_Comm                         communicator,
                         const CellGeometry              &geometry_,
                         const MeshParameters            &mesh,
                         const NonlinearSolverParameters &nonlinear_,
                         const LinearSolverParameters    &linear_,
                         const bool                       quiet)
    : LocalRheologyDiscretization(communicator, quiet, geometry_, mesh, nonlinear_, linear_)
    , fe(mesh.velocity_degree)
{
  geometry.validate();
}



SwirlSolver::SwirlSolver(MPI_Comm                         communicator,
                         const CoordinateSystem           coordinates_,
                         MeshGenerator                    generator,
                         const MeshParameters            &mesh,
                         const NonlinearSolverParameters &nonlinear_,
                         const LinearSolverParameters    &linear_,
                         const bool                       quiet)
    : SwirlSolver(communicator, CellGeometry(), mesh, nonlinear_, linear_, quiet)
{
  coordinates    = coordinates_;
  mesh_generator = std::move(generator);
  AssertThrow(mesh_generator, ExcMessage("SwirlSolver: no mesh generator given."));
}



double SwirlSolver::volume_weight(const Point<2> &x) const
{
  return solver::volume_weight(coordinates == CoordinateSystem::axisymmetric, x);
}



Tensor<1, 2>
SwirlSolver::shear_vector(const Point<2> &x, const double u, const Tensor<1, 2> &grad) const
{
  return solver::shear_vector(coordinates == CoordinateSystem::axisymmetric, x, u, grad);
}



void SwirlSolver::set_boundary_velocity(std::function<double(const Point<2> &)> velocity,
                                        const std::set<types::boundary_id>     &ids)
{
  prescribe_velocity(std::make_shared<ScalarFunctionFromFunctionObject<2>>(std::move(velocity)),
                     ids);
}



void SwirlSolver::set_pressure(std::function<double(double)> pressure)
{
  pressure_function = std::move(pressure);
}



void SwirlSolver::set_body_force(std::function<double(const Point<2> &)> force)
{
  body_force = std::move(force);
}



void SwirlSolver::refine_adaptively(const Vector<float>                &indicator,
                                    const AdaptiveRefinementParameters &refinement)
{
  AssertThrow(have_solution,
              ExcMessage("SwirlSolver::refine_adaptively: no solution to transfer (solve first)."));
  // Adaptive refinement of a distributed mesh is p4est's (a fullydistributed mesh is fixed
  // after partitioning; the parameters refuse Cycles > 0 with Partitioner = metis).
  auto *forest = dynamic_cast<parallel::distributed::Triangulation<2> *>(tria.get());
  AssertThrow(forest != nullptr,
              ExcMessage("SwirlSolver::refine_adaptively: needs the p4est mesh "
                         "(Mesh/Partitioner = p4est)."));
  auto &tria = *forest;
  AssertThrow(indicator.size() == tria.n_active_cells(),
              ExcMessage("SwirlSolver::refine_adaptively: one indicator per active cell needed."));
  namespace GR = parallel::distributed::GridRefinement;
  if (refinement.strategy == AdaptiveRefinementParameters::Strategy::fixed_number)
    GR::refine_and_coarsen_fixed_number(
        tria, indicator, refinement.refine_fraction, refinement.coarsen_fraction);
  else
    GR::refine_and_coarsen_fixed_fraction(
        tria, indicator, refinement.refine_fraction, refinement.coarsen_fraction);
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->is_locally_owned() &&
        static_cast<unsigned int>(cell->level()) >= refinement.maximum_level)
      cell->clear_refine_flag();

  parallel::distributed::SolutionTransfer<2, LA::MPI::Vector> transfer(dofs);
  tria.prepare_coarsening_and_refinement();
  transfer.prepare_for_coarsening_and_refinement(present_solution);
  tria.execute_coarsening_and_refinement();
  setup();
  LA::MPI::Vector owned(locally_owned, mpi_communicator);
  transfer.interpolate(owned);
  // The interpolant is continuous on the new mesh only once the hanging nodes are constrained;
  // the boundary values are the prescribed ones exactly (Newton updates keep them).
  nonzero_boundary_constraints.distribute(owned);
  present_solution = owned;
  have_solution    = true;
}



void SwirlSolver::setup()
{
  dofs.distribute_dofs(fe);
  // Boundary DoFs and their torque weights r_i (1 for the planar forces).
  make_constraints(
      ComponentMask(), {}, ComponentMask(), [this](const Point<2> &x) { return volume_weight(x); });

  reinit_system(system_matrix, present_solution, {&system_rhs, &full_residual, &newton_update});
  have_solution = false;
}



void SwirlSolver::assemble(const LA::MPI::Vector &u,
                           const double           floor,
                           const Linearization    linearization,
                           const bool             assemble_matrix,
                           LA::MPI::Vector       &rhs,
                           LA::MPI::Vector       &full) const
{
  const std::optional<dealii::TimerOutput::Scope> timing = timed_section(timer, "assembly");
  if (assemble_matrix)
    const_cast<LA::MPI::SparseMatrix &>(system_matrix) = 0.0;
  rhs  = 0.0;
  full = 0.0;

  const QGauss<2>    quadrature(fe.degree + 1);
  FEValues<2>        fe_values(map,
                        fe,
                        quadrature,
                        update_values | update_gradients | update_quadrature_points |
                            update_JxW_values);
  const unsigned int n  = fe.n_dofs_per_cell();
  const unsigned int nq = quadrature.size();

  FullMatrix<double>                   cell_matrix(n, n);
  Vector<double>                       cell_residual(n);
  std::vector<types::global_dof_index> indices(n);
  std::vector<double>                  u_q(nq);
  std::vector<Tensor<1, 2>>            grad_q(nq);
  std::vector<Tensor<1, 2>>            g_phi(n);

  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      fe_values.reinit(cell);
      fe_values.get_function_values(u, u_q);
      fe_values.get_function_gradients(u, grad_q);
      cell_matrix   = 0.0;
      cell_residual = 0.0;
      for (unsigned int q = 0; q < nq; ++q)
      {
        const Point<2> &x  = fe_values.quadrature_point(q);
        const double    rw = volume_weight(x) * fe_values.JxW(q);
        // gdot = |g| / 2 (Eq. 2.4 for pure swirl and for planar v_y(x, z)).
        const Tensor<1, 2> g    = shear_vector(x, u_q[q], grad_q[q]);
        const double       gdot = 0.5 * g.norm();

        ViscosityValue v;
        if (linearization == Linearization::newtonian)
          v.eta = 1.0;
        else
          v = viscosity(gdot, pressure_function(x[1]), x, floor);
        double dcoef = 0.0;
        if (linearization == Linearization::newton && gdot > 1e-300)
        {
          // Fraters et al. (2019): keep the tangent positive along g (eta + eta' gdot >= 0).
          double deta = v.deta_dgdot;
          if (v.eta + deta * gdot < 0.0)
            deta = -0.9 * v.eta / gdot;
          dcoef = deta / (4.0 * gdot);
        }
        const double f = body_force ? body_force(x) : 0.0;

        for (unsigned int i = 0; i < n; ++i)
          g_phi[i] = shear_vector(x, fe_values.shape_value(i, q), fe_values.shape_grad(i, q));
        for (unsigned int i = 0; i < n; ++i)
        {
          cell_residual(i) += (v.eta * (g * g_phi[i]) - f * fe_values.shape_value(i, q)) * rw;
          if (assemble_matrix)
          {
            const double gi = g * g_phi[i];
            for (unsigned int j = 0; j < n; ++j)
              cell_matrix(i, j) +=
                  (v.eta * (g_phi[j] * g_phi[i]) + dcoef * (g * g_phi[j]) * gi) * rw;
          }
        }
      }
      cell->get_dof_indices(indices);
      add_cell(indices,
               cell_residual,
               assemble_matrix ? &cell_matrix : nullptr,
               const_cast<LA::MPI::SparseMatrix &>(system_matrix),
               rhs,
               full);
    }
  if (assemble_matrix)
    const_cast<LA::MPI::SparseMatrix &>(system_matrix).compress(VectorOperation::add);
  rhs.compress(VectorOperation::add);
  full.compress(VectorOperation::add);
}



unsigned int SwirlSolver::solve_linear(LA::MPI::Vector       &x,
                                       const LA::MPI::Vector &b,
                                       const double           forcing,
                                       const double           absolute_tolerance)
{
  const std::optional<dealii::TimerOutput::Scope> timing = timed_section(timer, "linear solve");
  x                                                      = 0.0;
  // Eisenstat-Walker-type forcing: loose early, 'Relative tolerance' near convergence.
  const double tolerance =
      std::max({std::max(linear.relative_tolerance, std::min(1e-3, forcing)) * b.l2_norm(),
                absolute_tolerance,
                1e-300});
  SolverControl control(linear.max_iterations, tolerance);
  try
  {
    if (linear.type == "direct")
      solve_direct(system_matrix, x, b, control, mpi_communicator);
    else
    {
      LA::MPI::PreconditionAMG                 amg;
      LA::MPI::PreconditionAMG::AdditionalData data;
#ifdef GRANFLOW_LA_PETSC
      data.symmetric_operator = true;
#else
      data.elliptic              = true;
      data.higher_order_elements = fe.degree > 1;
      data.smoother_sweeps       = 2;
      data.aggregation_threshold = 0.02;
#endif
      amg.initialize(system_matrix, data);
      SolverCG<LA::MPI::Vector> cg(control);
      cg.solve(system_matrix, x, b, amg);
    }
  }
  catch (const SolverControl::NoConvergence &e)
  {
    std::ostringstream msg;
    msg << "the linear solver ('Linear solver/Type' = " << linear.type
        << ") did not reach the relative tolerance " << linear.relative_tolerance << " within "
        << e.last_step << " iterations (residual " << e.last_residual
        << "). Try 'Linear solver/Type = direct' for small meshes, a larger 'Linear "
           "solver/Maximum iterations', or a larger 'Rheology/Regularization/Strain rate "
           "floor'.";
    throw ComputationError(msg.str());
  }
  if (!std::isfinite(x.l2_norm()))
    throw ComputationError("the linear solver returned a non-finite Newton update; try a larger "
                           "'Rheology/Regularization/Strain rate floor' or more 'Nonlinear "
                           "solver/Picard iterations'.");
  zero_boundary_constraints.distribute(x);
  return control.last_step();
}



SolveStatistics SwirlSolver::solve(const bool warm_start)
{
  return solve_stages(warm_start, ContinuationOptions(), "SwirlSolver");
}



Torques SwirlSolver::torques() const
{
  Torques t;
  // Full 2 pi cell; planar: per unit length in y.
  const double cell_factor = coordinates == CoordinateSystem::axisymmetric ? 2.0 * M_PI : 1.0;
  std::tie(t.rotating, t.stationary) = reaction_moments(cell_factor);

  // Face integral 2 pi int r^2 (s . n) dl, s = eta_s g(u) (planar: int s . n dl).
  const unsigned int        n_q = fe.degree + 1;
  std::vector<double>       u_q(n_q);
  std::vector<Tensor<1, 2>> grad_q(n_q);
  std::tie(t.rotating_flux, t.static_flux) = boundary_face_integrals(
      map,
      dofs,
      n_q,
      rotating_ids,
      stationary_ids,
      cell_factor,
      [&](const FEFaceValues<2> &fv)
      {
        fv.get_function_values(present_solution, u_q);
        fv.get_function_gradients(present_solution, grad_q);
        double sum = 0.0;
        for (unsigned int q = 0; q < u_q.size(); ++q)
        {
          const Point<2>    &x = fv.quadrature_point(q);
          const Tensor<1, 2> g = shear_vector(x, u_q[q], grad_q[q]);
          const double eta = viscosity(0.5 * g.norm(), pressure_function(x[1]), x, final_floor).eta;
          const double arm = volume_weight(x) * volume_weight(x);
          sum += arm * eta * (g * fv.normal_vector(q)) * fv.JxW(q);
        }
        return sum;
      },
      mpi_communicator);
  return t;
}



double SwirlSolver::l2_error(const Function<2> &exact) const
{
  return l2_error(exact, {});
}



double SwirlSolver::l2_error(const Function<2>                           &exact,
                             const std::function<bool(const Point<2> &)> &region) const
{
  const QGauss<2> quadrature(fe.degree + 2);
  FEValues<2> fv(map, fe, quadrature, update_values | update_quadrature_points | update_JxW_values);
  std::vector<double> u_q(quadrature.size());
  double              sum = 0.0;
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned() && (!region || region(cell->center())))
    {
      fv.reinit(cell);
      fv.get_function_values(present_solution, u_q);
      for (unsigned int q = 0; q < u_q.size(); ++q)
      {
        const double e = u_q[q] - exact.value(fv.quadrature_point(q));
        sum += e * e * volume_weight(fv.quadrature_point(q)) * fv.JxW(q);
      }
    }
  return std::sqrt(Utilities::MPI::sum(sum, mpi_communicator));
}



void SwirlSolver::for_each_quadrature_point(const QuadraturePointVisitor &visit) const
{
  const QGauss<2>           quadrature(fe.degree + 1);
  FEValues<2>               fv(map,
                 fe,
                 quadrature,
                 update_values | update_gradients | update_quadrature_points | update_JxW_values);
  std::vector<double>       u_q(quadrature.size());
  std::vector<Tensor<1, 2>> grad_q(quadrature.size());
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      fv.reinit(cell);
      fv.get_function_values(present_solution, u_q);
      fv.get_function_gradients(present_solution, grad_q);
      for (unsigned int q = 0; q < u_q.size(); ++q)
      {
        const Point<2> &x    = fv.quadrature_point(q);
        const double    gdot = 0.5 * shear_vector(x, u_q[q], grad_q[q]).norm();
        visit(x, u_q[q], gdot, fv.JxW(q));
      }
    }
}



double SwirlSolver::jacobian_check(const double floor, const double epsilon) const
{
  return check_jacobian(floor, epsilon, present_solution.linfty_norm());
}
} // namespace granflow::solver
