#include "solver/swirl_solver.h"

#include "core/input_error.h"
#include "solver/split_bottom_mesh.h"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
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

#ifdef GRANFLOW_LA_PETSC
#include <deal.II/lac/petsc_solver.h>
#else
#include <deal.II/lac/trilinos_solver.h>
#endif

#include <cmath>
#include <iomanip>
#include <sstream>

namespace granflow::solver
{
using namespace dealii;

double Torques::relative_imbalance() const
{
  return std::abs(rotating + stationary) / std::max(std::abs(rotating), 1e-300);
}



SwirlSolver::SwirlSolver(MPI_Comm                         communicator,
                         const CellGeometry              &geometry_,
                         const MeshParameters            &mesh,
                         const NonlinearSolverParameters &nonlinear_,
                         const LinearSolverParameters    &linear_,
                         const bool                       quiet)
    : mpi_communicator(communicator)
    , geometry(geometry_)
    , mesh_parameters(mesh)
    , nonlinear(nonlinear_)
    , linear(linear_)
    , pcout(std::cout, !quiet && Utilities::MPI::this_mpi_process(communicator) == 0)
    , tria(communicator,
           Triangulation<2>::MeshSmoothing(Triangulation<2>::smoothing_on_refinement |
                                           Triangulation<2>::smoothing_on_coarsening))
    , fe(mesh.velocity_degree)
    , map(1)
    , dofs(tria)
    , pressure_function([](double) { return 0.0; })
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
  return coordinates == CoordinateSystem::axisymmetric ? x[0] : 1.0;
}



Tensor<1, 2>
SwirlSolver::shear_vector(const Point<2> &x, const double u, const Tensor<1, 2> &grad) const
{
  // Swirl: (du/dr - u/r, du/dz) (Eq. A.3); planar v_y(x, z): grad v_y.
  Tensor<1, 2> g = grad;
  if (coordinates == CoordinateSystem::axisymmetric)
    g[0] -= u / x[0];
  return g;
}



void SwirlSolver::set_boundary_velocity(std::function<double(const Point<2> &)> velocity,
                                        const std::set<types::boundary_id>     &ids)
{
  boundary_velocity = std::move(velocity);
  dirichlet_ids     = ids;
}



void SwirlSolver::set_torque_boundaries(const std::set<types::boundary_id> &rotating,
                                        const std::set<types::boundary_id> &stationary)
{
  rotating_ids   = rotating;
  stationary_ids = stationary;
}



void SwirlSolver::set_viscosity(ViscosityFunction f, const double final_strain_rate_floor)
{
  viscosity   = std::move(f);
  final_floor = final_strain_rate_floor;
}



void SwirlSolver::set_pressure(std::function<double(double)> pressure)
{
  pressure_function = std::move(pressure);
}



void SwirlSolver::set_body_force(std::function<double(const Point<2> &)> force)
{
  body_force = std::move(force);
}



void SwirlSolver::make_mesh()
{
  tria.clear();
  if (mesh_generator)
    mesh_generator(tria);
  else
    make_split_bottom_mesh(tria, geometry, mesh_parameters);
  setup();
}



void SwirlSolver::refine_global()
{
  tria.refine_global(1);
  have_solution = false;
  setup();
}



double SwirlSolver::minimal_cell_diameter() const
{
  return GridTools::minimal_cell_diameter(tria);
}



void SwirlSolver::setup()
{
  dofs.distribute_dofs(fe);
  locally_owned    = dofs.locally_owned_dofs();
  locally_relevant = DoFTools::extract_locally_relevant_dofs(dofs);

  hanging_constraints.clear();
  hanging_constraints.reinit(locally_relevant);
  DoFTools::make_hanging_node_constraints(dofs, hanging_constraints);
  hanging_constraints.close();

  AssertThrow(boundary_velocity, ExcMessage("SwirlSolver: no boundary velocity set."));
  const ScalarFunctionFromFunctionObject<2>         bc(boundary_velocity);
  const Functions::ZeroFunction<2>                  zero;
  std::map<types::boundary_id, const Function<2> *> nonzero_map, zero_map;
  for (const auto id : dirichlet_ids)
  {
    nonzero_map[id] = &bc;
    zero_map[id]    = &zero;
  }
  nonzero_constraints.clear();
  nonzero_constraints.reinit(locally_relevant);
  nonzero_constraints.merge(hanging_constraints);
  VectorTools::interpolate_boundary_values(map, dofs, nonzero_map, nonzero_constraints);
  nonzero_constraints.close();
  zero_constraints.clear();
  zero_constraints.reinit(locally_relevant);
  zero_constraints.merge(hanging_constraints);
  VectorTools::interpolate_boundary_values(map, dofs, zero_map, zero_constraints);
  zero_constraints.close();

  // Boundary DoFs and their torque weights r_i (1 for the planar forces; a DoF on both kinds of
  // boundary, the split vertex, counts half for each).
  dirichlet_dofs      = DoFTools::extract_boundary_dofs(dofs, ComponentMask(), dirichlet_ids);
  const IndexSet rot  = DoFTools::extract_boundary_dofs(dofs, ComponentMask(), rotating_ids);
  const IndexSet stat = DoFTools::extract_boundary_dofs(dofs, ComponentMask(), stationary_ids);
  std::map<types::global_dof_index, Point<2>> support;
  DoFTools::map_dofs_to_support_points(map, dofs, support);
  rotating_weights.clear();
  stationary_weights.clear();
  for (const auto i : locally_owned)
  {
    const bool in_rot = rot.is_element(i), in_stat = stat.is_element(i);
    if (!in_rot && !in_stat)
      continue;
    const double r = volume_weight(support.at(i));
    const double w = (in_rot && in_stat) ? 0.5 : 1.0;
    if (in_rot)
      rotating_weights[i] = w * r;
    if (in_stat)
      stationary_weights[i] = w * r;
  }

  DynamicSparsityPattern dsp(locally_relevant);
  DoFTools::make_sparsity_pattern(dofs, dsp, zero_constraints, false);
  SparsityTools::distribute_sparsity_pattern(
      dsp, locally_owned, mpi_communicator, locally_relevant);
  system_matrix.reinit(locally_owned, locally_owned, dsp, mpi_communicator);

  present_solution.reinit(locally_owned, locally_relevant, mpi_communicator);
  system_rhs.reinit(locally_owned, mpi_communicator);
  full_residual.reinit(locally_owned, mpi_communicator);
  newton_update.reinit(locally_owned, mpi_communicator);
  have_solution = false;
}



void SwirlSolver::assemble(const LA::MPI::Vector &u,
                           const double           floor,
                           const Linearization    linearization,
                           const bool             assemble_matrix,
                           LA::MPI::Vector       &rhs,
                           LA::MPI::Vector       &full) const
{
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
  Vector<double>                       cell_residual(n), cell_rhs(n);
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
      for (unsigned int i = 0; i < n; ++i)
        cell_rhs(i) = -cell_residual(i);
      if (assemble_matrix)
        zero_constraints.distribute_local_to_global(
            cell_matrix,
            cell_rhs,
            indices,
            const_cast<LA::MPI::SparseMatrix &>(system_matrix),
            rhs);
      else
        zero_constraints.distribute_local_to_global(cell_rhs, indices, rhs);
      hanging_constraints.distribute_local_to_global(cell_residual, indices, full);
    }
  if (assemble_matrix)
    const_cast<LA::MPI::SparseMatrix &>(system_matrix).compress(VectorOperation::add);
  rhs.compress(VectorOperation::add);
  full.compress(VectorOperation::add);
}



double SwirlSolver::residual_ratio(const LA::MPI::Vector &rhs, const LA::MPI::Vector &full) const
{
  double reaction2 = 0.0;
  for (const auto i : dirichlet_dofs)
    if (locally_owned.is_element(i))
      reaction2 += full[i] * full[i];
  reaction2             = Utilities::MPI::sum(reaction2, mpi_communicator);
  const double interior = rhs.l2_norm();
  return interior / (reaction2 > 0.0 ? std::sqrt(reaction2) : 1.0);
}



unsigned int
SwirlSolver::solve_linear(LA::MPI::Vector &x, const LA::MPI::Vector &b, const double forcing)
{
  x = 0.0;
  // Eisenstat-Walker-type forcing: loose early, 'Relative tolerance' near convergence.
  const double tolerance =
      std::max(std::max(linear.relative_tolerance, std::min(1e-3, forcing)) * b.l2_norm(), 1e-300);
  SolverControl control(linear.max_iterations, tolerance);
  try
  {
    if (linear.type == "direct")
    {
#ifdef GRANFLOW_LA_PETSC
      PETScWrappers::SparseDirectMUMPS direct(control, mpi_communicator);
      direct.solve(system_matrix, x, b);
#else
      TrilinosWrappers::SolverDirect::AdditionalData data(false, "Amesos_Klu");
      TrilinosWrappers::SolverDirect                 direct(control, data);
      direct.solve(system_matrix, x, b);
#endif
    }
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
  zero_constraints.distribute(x);
  return control.last_step();
}



SolveStatistics SwirlSolver::solve(const bool warm_start)
{
  last_stats = SolveStatistics();
  try
  {
    solve_stages(warm_start, last_stats);
  }
  catch (const ComputationError &)
  {
    have_solution = false;
    throw;
  }
  return last_stats;
}



void SwirlSolver::solve_stages(const bool warm_start, SolveStatistics &stats)
{
  AssertThrow(viscosity, ExcMessage("SwirlSolver: no viscosity set."));
  Timer timer;

  LA::MPI::Vector owned(locally_owned, mpi_communicator);
  LA::MPI::Vector evaluation_point(locally_owned, locally_relevant, mpi_communicator);
  LA::MPI::Vector trial_rhs(locally_owned, mpi_communicator),
      trial_full(locally_owned, mpi_communicator);

  auto log = [&](const IterationRecord &rec)
  {
    stats.history.push_back(rec);
    pcout << "  stage " << rec.stage << "  gdot_0 " << std::setw(9) << std::setprecision(3)
          << rec.strain_rate_floor << "  " << std::setw(9) << rec.kind << " " << std::setw(3)
          << rec.iteration << "  residual " << std::setw(10) << std::setprecision(4) << rec.residual
          << "  step " << std::setw(6) << rec.step_length << "  linear " << std::setw(4)
          << rec.linear_iterations << "  t " << std::setprecision(3) << rec.time << " s"
          << std::endl;
  };

  // Strain-rate floors of the continuation, from the start value down to the requested one.
  std::vector<double> floors;
  if (!warm_start)
    for (double f = nonlinear.continuation_start_floor; f > final_floor * (1.0 + 1e-12);
         f *= nonlinear.continuation_factor)
      floors.push_back(f);
  floors.push_back(final_floor);

  if (!warm_start || !have_solution)
  {
    // Newtonian start (eta = 1): one linear solve from the lifted boundary values.
    owned = 0.0;
    nonzero_constraints.distribute(owned);
    present_solution = owned;
    assemble(present_solution,
             floors.front(),
             Linearization::newtonian,
             true,
             system_rhs,
             full_residual);
    const unsigned int its = solve_linear(newton_update, system_rhs, 0.0);
    owned.add(1.0, newton_update);
    nonzero_constraints.distribute(owned);
    present_solution = owned;
    stats.total_linear_iterations += its;
    log({0, floors.front(), 0, "newtonian", 0.0, 1.0, its, timer.wall_time()});
  }

  double ratio = 0.0;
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
      assemble(present_solution,
               floor,
               picard ? Linearization::picard : Linearization::newton,
               true,
               system_rhs,
               full_residual);
      ratio = residual_ratio(system_rhs, full_residual);
      if (!picard && ratio < tolerance)
      {
        stage_converged = true;
        log({stage, floor, it, "converged", ratio, 0.0, 0, timer.wall_time()});
        break;
      }
      if (it == n_picard + nonlinear.max_iterations)
        break;
      const unsigned int its = solve_linear(newton_update, system_rhs, ratio);
      stats.total_linear_iterations += its;

      // Backtracking line search on the interior residual (Armijo).
      const double norm0 = system_rhs.l2_norm();
      double       alpha = 1.0;
      while (true)
      {
        owned = present_solution;
        owned.add(alpha, newton_update);
        evaluation_point = owned;
        if (!nonlinear.line_search)
          break;
        assemble(evaluation_point, floor, Linearization::newton, false, trial_rhs, trial_full);
        const double norm = trial_rhs.l2_norm();
        if (std::isfinite(norm) && norm <= (1.0 - 1e-4 * alpha) * norm0)
          break;
        if (alpha * 0.5 < nonlinear.min_step_length)
          break;
        alpha *= 0.5;
      }
      present_solution = evaluation_point;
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
      msg << "Newton did not converge in continuation stage " << stage << " (strain-rate floor "
          << floor << " 1/s): residual ratio " << ratio << " after " << nonlinear.max_iterations
          << " iterations, criterion 'Nonlinear "
          << "solver/" << (last ? "Tolerance" : "Stage tolerance") << "' = " << tolerance
          << ". Try more 'Nonlinear solver/Maximum iterations', a gentler 'Continuation "
             "factor' (closer to 1), more 'Picard iterations', or a larger "
             "'Rheology/Regularization/Strain rate floor'.";
      stats.final_residual = ratio;
      have_solution        = false;
      throw ComputationError(msg.str());
    }
  }
  stats.converged      = true;
  stats.final_residual = ratio;
  have_solution        = true;
}



Torques SwirlSolver::torques() const
{
  Torques t;
  // Reactions: R_i at the prescribed DoFs is the discrete boundary traction moment.
  LA::MPI::Vector rhs(locally_owned, mpi_communicator), full(locally_owned, mpi_communicator);
  assemble(present_solution, final_floor, Linearization::newton, false, rhs, full);
  for (const auto &[i, w] : rotating_weights)
    t.rotating += full[i] * w;
  for (const auto &[i, w] : stationary_weights)
    t.stationary += full[i] * w;
  // Full 2 pi cell; planar: per unit length in y.
  const double cell_factor = coordinates == CoordinateSystem::axisymmetric ? 2.0 * M_PI : 1.0;
  t.rotating               = cell_factor * Utilities::MPI::sum(t.rotating, mpi_communicator);
  t.stationary             = cell_factor * Utilities::MPI::sum(t.stationary, mpi_communicator);

  // Face integral 2 pi int r^2 (s . n) dl, s = eta_s g(u) (planar: int s . n dl).
  const QGauss<1>           face_quadrature(fe.degree + 1);
  FEFaceValues<2>           fv(map,
                     fe,
                     face_quadrature,
                     update_values | update_gradients | update_quadrature_points |
                         update_JxW_values | update_normal_vectors);
  std::vector<double>       u_q(face_quadrature.size());
  std::vector<Tensor<1, 2>> grad_q(face_quadrature.size());
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
        {
          const auto id     = cell->face(f)->boundary_id();
          const bool is_rot = rotating_ids.count(id) > 0, is_stat = stationary_ids.count(id) > 0;
          if (!is_rot && !is_stat)
            continue;
          fv.reinit(cell, f);
          fv.get_function_values(present_solution, u_q);
          fv.get_function_gradients(present_solution, grad_q);
          double sum = 0.0;
          for (unsigned int q = 0; q < u_q.size(); ++q)
          {
            const Point<2>    &x = fv.quadrature_point(q);
            const Tensor<1, 2> g = shear_vector(x, u_q[q], grad_q[q]);
            const double       eta =
                viscosity(0.5 * g.norm(), pressure_function(x[1]), x, final_floor).eta;
            const double arm = volume_weight(x) * volume_weight(x);
            sum += arm * eta * (g * fv.normal_vector(q)) * fv.JxW(q);
          }
          (is_rot ? t.rotating_flux : t.static_flux) += cell_factor * sum;
        }
  t.rotating_flux = Utilities::MPI::sum(t.rotating_flux, mpi_communicator);
  t.static_flux   = Utilities::MPI::sum(t.static_flux, mpi_communicator);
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



void SwirlSolver::zero_constrained_entries(LA::MPI::Vector &v) const
{
  for (const auto i : locally_owned)
    if (zero_constraints.is_constrained(i))
      v[i] = 0.0;
  v.compress(VectorOperation::insert);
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
  LA::MPI::Vector rhs(locally_owned, mpi_communicator), full(locally_owned, mpi_communicator);
  assemble(present_solution, floor, Linearization::newton, true, rhs, full);

  // Deterministic direction, zero at prescribed DoFs, conforming at hanging nodes.
  LA::MPI::Vector direction(locally_owned, mpi_communicator);
  for (const auto i : locally_owned)
    direction[i] = std::sin(1.0 + 0.7 * static_cast<double>(i));
  direction.compress(VectorOperation::insert);
  zero_constraints.distribute(direction);

  LA::MPI::Vector jd(locally_owned, mpi_communicator);
  system_matrix.vmult(jd, direction);
  zero_constrained_entries(jd);

  LA::MPI::Vector owned(locally_owned, mpi_communicator);
  LA::MPI::Vector point(locally_owned, locally_relevant, mpi_communicator);
  LA::MPI::Vector r_plus(locally_owned, mpi_communicator), r_minus(locally_owned, mpi_communicator);
  const double    h = epsilon * std::max(present_solution.linfty_norm(), 1e-300);
  owned             = present_solution;
  owned.add(h, direction);
  point = owned;
  assemble(point, floor, Linearization::newton, false, r_plus, full);
  owned = present_solution;
  owned.add(-h, direction);
  point = owned;
  assemble(point, floor, Linearization::newton, false, r_minus, full);
  // rhs vectors hold -R: J d = -(rhs(u + h d) - rhs(u - h d)) / (2 h).
  LA::MPI::Vector fd(locally_owned, mpi_communicator);
  fd = r_minus;
  fd.add(-1.0, r_plus);
  fd *= 1.0 / (2.0 * h);
  zero_constrained_entries(fd);
  const double norm = jd.l2_norm();
  fd.add(-1.0, jd);
  return fd.l2_norm() / std::max(norm, 1e-300);
}
} // namespace granflow::solver
