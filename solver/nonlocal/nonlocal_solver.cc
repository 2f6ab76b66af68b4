#include "solver/nonlocal/nonlocal_solver.h"

#include "core/input_error.h"
#include "solver/direct_solve.h"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <tuple>

namespace granflow::solver::nonlocal
{
using namespace dealii;

namespace
{
/** @brief u = velocity(x) as component 0 of a two-component (u, g) function. */
class VelocityOnly : public Function<2>
{
public:
  explicit VelocityOnly(std::function<double(const Point<2> &)> f)
      : Function<2>(2)
      , f(std::move(f))
  {
  }
  double value(const Point<2> &x, const unsigned int component) const override
  {
    return component == 0 ? f(x) : 0.0;
  }

private:
  std::function<double(const Point<2> &)> f;
};
} // namespace



NonlocalSolver::NonlocalSolver(MPI_Comm                          communicator,
                               const Geometry                    geometry,
                               const unsigned int                degree,
                               const FluidityModel              &model,
                               const NonlocalSolverParameters   &parameters,
                               const bool                        quiet,
                               const MeshParameters::Partitioner partitioner)
    : Discretization(communicator, quiet, partitioner)
    , geom(geometry)
    , fluidity(model)
    , prm(parameters)
    // Q_k velocity, Q_1 fluidity: a bilinear g is positive wherever its nodal values are, so
    // the positivity projection of the nodes keeps eta = p/(2g) finite at every point.
    , fe(FE_Q<2>(degree), 1, FE_Q<2>(1), 1)
    , pressure_function([](const Point<2> &) { return 0.0; })
{
  prm.validate();
}



void NonlocalSolver::set_boundary_velocity(std::function<double(const Point<2> &)> velocity,
                                           const std::set<types::boundary_id>     &ids)
{
  prescribe_velocity(std::make_shared<VelocityOnly>(std::move(velocity)), ids);
}



void NonlocalSolver::set_pressure(std::function<double(const Point<2> &)> pressure)
{
  pressure_function = std::move(pressure);
}



void NonlocalSolver::setup()
{
  dofs.distribute_dofs(fe);
  const ComponentMask u_mask(std::vector<bool>{true, false});
  u_dofs = DoFTools::extract_dofs(dofs, u_mask);
  // Torque weights r_i of the prescribed velocity DoFs.
  make_constraints(u_mask,
                   {},
                   u_mask,
                   [this](const Point<2> &x)
                   { return volume_weight(geom == Geometry::axisymmetric, x); });

  reinit_system(
      system_matrix, present_solution, {&system_rhs, &full_residual, &residual_scale, &update});
}



void NonlocalSolver::assemble(const LA::MPI::Vector &point,
                              const Linearization    linearization,
                              const bool             assemble_matrix,
                              LA::MPI::Vector       &rhs,
                              LA::MPI::Vector       &full,
                              LA::MPI::Vector       *scale) const
{
  const std::optional<dealii::TimerOutput::Scope> timing = timed_section(timer, "assembly");
  auto &matrix = const_cast<LA::MPI::SparseMatrix &>(system_matrix);
  if (assemble_matrix)
    matrix = 0.0;
  rhs  = 0.0;
  full = 0.0;
  if (scale != nullptr)
    *scale = 0.0;

  const bool                       axisymmetric = geom == Geometry::axisymmetric;
  const unsigned int               n            = fe.n_dofs_per_cell();
  const FEValuesExtractors::Scalar u_ex(0), g_ex(1);
  const UpdateFlags                flags =
      update_values | update_gradients | update_quadrature_points | update_JxW_values;
  // Momentum and diffusion with Gauss points; the reaction term of the fluidity equation at
  // the vertices (lumped, Gauss-Lobatto) when asked: then the Q_1 fluidity block is an
  // M-matrix on the graded rectangles and the discrete g stays positive where it decays
  // steeply into the static zone (consistent Q_1 undershoots there).
  const bool             lumped = prm.lumped_reaction;
  const QGauss<2>        gauss(fe.degree + 1);
  const QGaussLobatto<2> lobatto(2);
  FEValues<2>            fv_gauss(map, fe, gauss, flags);
  FEValues<2>            fv_lobatto(map, fe, lobatto, flags);

  FullMatrix<double>                   cell_matrix(n, n);
  Vector<double>                       cell_residual(n), cell_scale(n);
  std::vector<types::global_dof_index> indices(n);
  std::vector<double>                  u_q, g_q;
  std::vector<Tensor<1, 2>>            du_q, dg_q;
  std::vector<Tensor<1, 2>>            G_i(n), grad_g(n);
  std::vector<double>                  phi_g(n);

  const bool   coupled             = linearization == Linearization::newton;
  const double Ad                  = fluidity.amplitude() * fluidity.material().particle_diameter;
  const double damping_coefficient = damping / (Ad * Ad);

  // Add the terms of one quadrature rule: bulk = momentum + diffusion, reaction = F w.
  auto add_terms = [&](FEValues<2> &fv, const bool bulk, const bool reaction)
  {
    const unsigned int nq = fv.n_quadrature_points;
    u_q.resize(nq);
    g_q.resize(nq);
    du_q.resize(nq);
    dg_q.resize(nq);
    fv[u_ex].get_function_values(point, u_q);
    fv[u_ex].get_function_gradients(point, du_q);
    fv[g_ex].get_function_values(point, g_q);
    fv[g_ex].get_function_gradients(point, dg_q);
    for (unsigned int q = 0; q < nq; ++q)
    {
      const Point<2>     &x       = fv.quadrature_point(q);
      const double        rw      = volume_weight(axisymmetric, x) * fv.JxW(q);
      const Tensor<1, 2>  G       = shear_vector(axisymmetric, x, u_q[q], du_q[q]);
      const double        gdot    = 0.5 * G.norm(); // Eq. 2.4
      const double        g       = g_q[q];
      const FluidityPoint fp      = fluidity.evaluate(gdot, g, pressure_function(x));
      const double        deta_dg = -fp.eta * fp.dgeff_dg / fp.g_eff;
      // Far from the solution the dependence of xi on mu is left out of the matrix (xi
      // lagged): with it the fluidity block is indefinite where g exceeds g_loc near
      // mu = mu_s; without it the block is positive (1/xi^2 (1 + mu dg_loc/dmu / g)).
      const double dF_dmu = exact_jacobian ? fp.dF_dmu : fp.dF_dmu_loc;
      const double a_gu   = dF_dmu * fp.dmu_dgdot2 * 0.5;
      // Pseudo-transient damping (matrix only): theta / (A d)^2 on the g-block.
      const double a_gg = fp.dF_dg + dF_dmu * fp.dmu_dg + damping_coefficient;

      for (unsigned int i = 0; i < n; ++i)
      {
        G_i[i]    = shear_vector(axisymmetric, x, fv[u_ex].value(i, q), fv[u_ex].gradient(i, q));
        phi_g[i]  = fv[g_ex].value(i, q);
        grad_g[i] = fv[g_ex].gradient(i, q);
      }
      for (unsigned int i = 0; i < n; ++i)
      {
        const double GGi = G * G_i[i];
        if (bulk)
          cell_residual(i) += (fp.eta * GGi + dg_q[q] * grad_g[i]) * rw;
        if (reaction)
        {
          cell_residual(i) += fp.reaction * phi_g[i] * rw;
          cell_scale(i) += (std::abs(g) + fp.g_loc) * fp.dF_dg * std::abs(phi_g[i]) * rw;
        }
        if (!assemble_matrix)
          continue;
        for (unsigned int j = 0; j < n; ++j)
        {
          double a = 0.0;
          if (bulk)
          {
            a += fp.eta * (G_i[j] * G_i[i]) + grad_g[j] * grad_g[i];
            if (coupled)
              a += deta_dg * phi_g[j] * GGi;
          }
          if (reaction)
          {
            a += a_gg * phi_g[j] * phi_g[i];
            if (coupled)
              a += a_gu * (G * G_i[j]) * phi_g[i];
          }
          cell_matrix(i, j) += a * rw;
        }
      }
    }
  };

  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      cell_matrix   = 0.0;
      cell_residual = 0.0;
      cell_scale    = 0.0;
      fv_gauss.reinit(cell);
      add_terms(fv_gauss, true, !lumped);
      if (lumped)
      {
        fv_lobatto.reinit(cell);
        add_terms(fv_lobatto, false, true);
      }
      cell->get_dof_indices(indices);
      add_cell(indices, cell_residual, assemble_matrix ? &cell_matrix : nullptr, matrix, rhs, full);
      if (scale != nullptr)
        hanging_constraints.distribute_local_to_global(cell_scale, indices, *scale);
    }
  if (assemble_matrix)
    matrix.compress(VectorOperation::add);
  rhs.compress(VectorOperation::add);
  full.compress(VectorOperation::add);
  if (scale != nullptr)
    scale->compress(VectorOperation::add);
}



std::array<double, 4> NonlocalSolver::residual_norms(const LA::MPI::Vector &rhs,
                                                     const LA::MPI::Vector &full,
                                                     const LA::MPI::Vector &scale) const
{
  std::array<double, 4> sums{{0.0, 0.0, 0.0, 0.0}}; // interior u, reaction u, g, g scale
  for (const auto i : locally_owned)
  {
    if (u_dofs.is_element(i))
    {
      sums[0] += rhs[i] * rhs[i];
      if (dirichlet_dofs.is_element(i))
        sums[1] += full[i] * full[i];
    }
    else
    {
      sums[2] += rhs[i] * rhs[i];
      sums[3] += scale[i] * scale[i];
    }
  }
  Utilities::MPI::sum(
      ArrayView<const double>(sums.data(), 4), mpi_communicator, ArrayView<double>(sums.data(), 4));
  for (auto &x : sums)
    x = std::sqrt(x);
  if (!(sums[1] > 0.0))
    sums[1] = 1.0;
  if (!(sums[3] > 0.0))
    sums[3] = 1.0;
  return sums;
}



void NonlocalSolver::solve_linear(LA::MPI::Vector &x, const LA::MPI::Vector &b)
{
  const std::optional<dealii::TimerOutput::Scope> timing = timed_section(timer, "linear solve");
  x                                                      = 0.0;
  SolverControl control(1, 0.0);
  try
  {
    solve_direct(system_matrix, x, b, control, mpi_communicator);
  }
  catch (const dealii::ExceptionBase &e)
  {
    throw ComputationError("the nonlocal solver's sparse direct solve failed (singular Newton "
                           "matrix); try more 'Nonlocal solver/Amplitude continuation stages', "
                           "a larger 'Pseudo time damping' or 'Staggered iterations' = 0.");
  }
  if (!std::isfinite(x.l2_norm()))
    throw ComputationError("the nonlocal solver's linear solve returned a non-finite update; try "
                           "a larger 'Nonlocal solver/Fluidity floor' or 'Friction floor'.");
  zero_boundary_constraints.distribute(x);
}



void NonlocalSolver::initial_guess()
{
  // Velocity lifted from the boundary values with a uniform fluidity: a linear (Newtonian-like,
  // eta = p / (2 g_0)) problem; then g = the mean local fluidity of that velocity field.
  LA::MPI::Vector owned(locally_owned, mpi_communicator);
  owned = 0.0;
  for (const auto i : locally_owned)
    if (!u_dofs.is_element(i))
      owned[i] = 1.0; // g = 1/s
  owned.compress(VectorOperation::insert);
  nonzero_boundary_constraints.distribute(owned);
  present_solution = owned;
  assemble(present_solution, Linearization::staggered_u, true, system_rhs, full_residual, nullptr);
  solve_linear(update, system_rhs);
  for (const auto i : locally_owned)
    if (!u_dofs.is_element(i))
      update[i] = 0.0;
  update.compress(VectorOperation::insert);
  owned.add(1.0, update);
  nonzero_boundary_constraints.distribute(owned);
  present_solution = owned;

  // Volume-weighted mean local fluidity.
  const bool                       axisymmetric = geom == Geometry::axisymmetric;
  const QGauss<2>                  quadrature(fe.degree + 1);
  FEValues<2>                      fv(map,
                 fe,
                 quadrature,
                 update_values | update_gradients | update_quadrature_points | update_JxW_values);
  const FEValuesExtractors::Scalar u_ex(0);
  std::vector<double>              u_q(quadrature.size());
  std::vector<Tensor<1, 2>>        du_q(quadrature.size());
  double                           sums[2] = {0.0, 0.0};
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      fv.reinit(cell);
      fv[u_ex].get_function_values(present_solution, u_q);
      fv[u_ex].get_function_gradients(present_solution, du_q);
      for (unsigned int q = 0; q < u_q.size(); ++q)
      {
        const Point<2> &x = fv.quadrature_point(q);
        const double    r = volume_weight(axisymmetric, x);
        const auto      G = shear_vector(axisymmetric, x, u_q[q], du_q[q]);
        sums[0] +=
            fluidity.local_fluidity_of_rate(0.5 * G.norm(), pressure_function(x)) * r * fv.JxW(q);
        sums[1] += r * fv.JxW(q);
      }
    }
  Utilities::MPI::sum(
      ArrayView<const double>(sums, 2), mpi_communicator, ArrayView<double>(sums, 2));
  const double g0 = std::max(sums[0] / sums[1], 10.0 * fluidity.floors().fluidity);
  for (const auto i : locally_owned)
    if (!u_dofs.is_element(i))
      owned[i] = g0;
  owned.compress(VectorOperation::insert);
  nonzero_boundary_constraints.distribute(owned);
  present_solution = owned;
  pcout << "  nonlocal start: uniform fluidity " << g0 << " 1/s" << std::endl;
}



NonlocalStatistics NonlocalSolver::solve()
{
  stats = NonlocalStatistics();
  Timer timer;
  if (!have_initial_state)
    initial_guess();
  const double A      = fluidity.amplitude();
  const auto   stages = prm.continuation_stages(A);
  stats.history.push_back({0,
                           stages.front().second,
                           stages.front().first,
                           0,
                           "start",
                           0.0,
                           0.0,
                           1.0,
                           timer.wall_time()});
  try
  {
    for (unsigned int s = 0; s < stages.size(); ++s)
      run_stage(s, stages[s].first, stages[s].second, s + 1 == stages.size(), timer);
  }
  catch (...)
  {
    fluidity.set_amplitude(A);
    throw;
  }
  fluidity.set_amplitude(A);
  stats.converged = true;
  return stats;
}



void NonlocalSolver::run_stage(const unsigned int stage,
                               const double       amplitude,
                               const double       floor,
                               const bool         last,
                               Timer             &timer)
{
  fluidity.set_friction_floor(floor);
  fluidity.set_amplitude(amplitude);
  const double tolerance = last ? prm.tolerance : prm.stage_tolerance;

  LA::MPI::Vector owned(locally_owned, mpi_communicator);
  LA::MPI::Vector trial(locally_owned, locally_relevant, mpi_communicator);
  LA::MPI::Vector trial_rhs(locally_owned, mpi_communicator),
      trial_full(locally_owned, mpi_communicator), trial_scale(locally_owned, mpi_communicator);

  auto log = [&](const NonlocalIteration &rec)
  {
    stats.history.push_back(rec);
    pcout << "  stage " << rec.stage << "  A " << std::setw(8) << std::setprecision(3)
          << rec.amplitude << "  delta_0 " << std::setw(8) << rec.friction_floor << "  "
          << std::setw(9) << rec.kind << " " << std::setw(3) << rec.iteration << "  residual u "
          << std::setw(10) << std::setprecision(4) << rec.residual_u << "  g " << std::setw(10)
          << rec.residual_g << "  step " << std::setw(6) << rec.step_length << "  theta "
          << std::setw(9) << rec.damping << "  t " << std::setprecision(3) << rec.time << " s"
          << std::endl;
  };

  // Keep only the entries of one unknown in a vector.
  auto keep = [&](LA::MPI::Vector &v, const bool keep_u)
  {
    for (const auto i : locally_owned)
      if (u_dofs.is_element(i) != keep_u)
        v[i] = 0.0;
    v.compress(VectorOperation::insert);
  };

  const unsigned int n_staggered = stage == 0 ? prm.staggered_iterations : 0;
  damping                        = prm.pseudo_time_damping;
  exact_jacobian                 = false;
  std::pair<double, double> ratio{0.0, 0.0};
  bool                      converged = false;
  for (unsigned int it = 0; it <= n_staggered + prm.max_iterations; ++it)
  {
    const bool staggered = it < n_staggered;
    if (staggered)
    {
      // Block Gauss-Seidel: the velocity with g frozen (a linear problem), then a Newton step
      // of the fluidity equation with u frozen, both relaxed.
      assemble(present_solution,
               Linearization::staggered_u,
               true,
               system_rhs,
               full_residual,
               &residual_scale);
      const auto nrm = residual_norms(system_rhs, full_residual, residual_scale);
      ratio          = {nrm[0] / nrm[1], nrm[2] / nrm[3]};
      for (const bool u_part : {true, false})
      {
        if (!u_part)
          assemble(present_solution,
                   Linearization::staggered_g,
                   true,
                   system_rhs,
                   full_residual,
                   nullptr);
        solve_linear(update, system_rhs);
        keep(update, u_part);
        owned = present_solution;
        owned.add(prm.relaxation, update);
        project_positive(owned);
        present_solution = owned;
      }
      ++stats.staggered_iterations;
      log({stage,
           floor,
           amplitude,
           it,
           "staggered",
           ratio.first,
           ratio.second,
           prm.relaxation,
           timer.wall_time()});
      continue;
    }

    exact_jacobian = std::max(ratio.first, ratio.second) < prm.exact_jacobian_below;
    assemble(
        present_solution, Linearization::newton, true, system_rhs, full_residual, &residual_scale);
    const auto nrm = residual_norms(system_rhs, full_residual, residual_scale);
    ratio          = {nrm[0] / nrm[1], nrm[2] / nrm[3]};
    if (std::max(ratio.first, ratio.second) < tolerance)
    {
      converged = true;
      log({stage,
           floor,
           amplitude,
           it,
           "converged",
           ratio.first,
           ratio.second,
           0.0,
           timer.wall_time()});
      break;
    }
    if (it == n_staggered + prm.max_iterations || !std::isfinite(ratio.first + ratio.second))
      break;
    solve_linear(update, system_rhs);

    // Backtracking line search on the sum of the two residual ratios (Armijo).
    const double merit0 = ratio.first + ratio.second;
    double       alpha  = 1.0;
    double       merit  = merit0;
    while (true)
    {
      owned = present_solution;
      owned.add(alpha, update);
      project_positive(owned);
      trial = owned;
      if (!prm.line_search)
        break;
      assemble(trial, Linearization::newton, false, trial_rhs, trial_full, &trial_scale);
      // Same denominators as at the present point, so that the merit function is one.
      const auto rt = residual_norms(trial_rhs, trial_full, trial_scale);
      merit         = rt[0] / nrm[1] + rt[2] / nrm[3];
      if (std::isfinite(merit) && merit <= (1.0 - 1e-4 * alpha) * merit0)
        break;
      if (alpha * 0.5 < prm.min_step_length)
        break;
      alpha *= 0.5;
    }
    present_solution = trial;
    ++stats.newton_iterations;
    // Switched evolution relaxation: less damping as the residual falls, more after a cut step.
    if (alpha < 1.0)
      damping = std::max(2.0 * damping, 1e-3 * prm.pseudo_time_damping);
    else
      damping *= std::clamp(merit / merit0, 0.1, 0.5);
    if (damping < 1e-8 * prm.pseudo_time_damping)
      damping = 0.0;
    log({stage,
         floor,
         amplitude,
         it,
         "newton",
         ratio.first,
         ratio.second,
         alpha,
         timer.wall_time(),
         damping});
  }
  ++stats.stages;
  stats.final_residual = std::max(ratio.first, ratio.second);
  if (!converged)
  {
    std::ostringstream msg;
    msg << "the nonlocal fluidity iteration did not converge in continuation stage " << stage
        << " (A = " << amplitude << ", friction floor " << floor << "): residual ratios u "
        << ratio.first << ", g " << ratio.second << " after " << prm.max_iterations
        << " Newton steps, criterion "
        << "'Nonlocal solver/" << (last ? "Tolerance" : "Stage tolerance") << "' = " << tolerance
        << ". Try more 'Nonlocal solver/Maximum iterations' or 'Staggered iterations', a "
           "gentler 'Continuation factor' (closer to 1), or a larger 'Friction floor'.";
    throw ComputationError(msg.str());
  }
}



std::pair<double, double> NonlocalSolver::jacobian_check(const double epsilon)
{
  const double saved = damping;
  damping            = 0.0;
  exact_jacobian     = true;
  assemble(present_solution, Linearization::newton, true, system_rhs, full_residual, nullptr);
  damping = saved;

  // Deterministic direction, zero at prescribed DoFs, scaled per unknown.
  const double    u_scale = present_solution.linfty_norm();
  LA::MPI::Vector direction(locally_owned, mpi_communicator);
  for (const auto i : locally_owned)
  {
    const double s = std::sin(1.0 + 0.7 * static_cast<double>(i));
    direction[i]   = u_dofs.is_element(i) ? s * 1e-2 * u_scale : s * 1e-2 * present_solution[i];
  }
  direction.compress(VectorOperation::insert);
  zero_boundary_constraints.distribute(direction);
  for (const auto i : locally_owned)
    if (zero_boundary_constraints.is_constrained(i))
      direction[i] = 0.0;
  direction.compress(VectorOperation::insert);

  LA::MPI::Vector jd(locally_owned, mpi_communicator);
  system_matrix.vmult(jd, direction);

  LA::MPI::Vector owned(locally_owned, mpi_communicator);
  LA::MPI::Vector point(locally_owned, locally_relevant, mpi_communicator);
  LA::MPI::Vector r_plus(locally_owned, mpi_communicator), r_minus(locally_owned, mpi_communicator),
      full(locally_owned, mpi_communicator);
  owned = present_solution;
  owned.add(epsilon, direction);
  point = owned;
  assemble(point, Linearization::newton, false, r_plus, full, nullptr);
  owned = present_solution;
  owned.add(-epsilon, direction);
  point = owned;
  assemble(point, Linearization::newton, false, r_minus, full, nullptr);
  double sums[4] = {0.0, 0.0, 0.0, 0.0};
  for (const auto i : locally_owned)
  {
    if (zero_boundary_constraints.is_constrained(i))
      continue;
    const double fd = (r_minus[i] - r_plus[i]) / (2.0 * epsilon); // rhs holds -R
    const int    b  = u_dofs.is_element(i) ? 0 : 2;
    sums[b] += (fd - jd[i]) * (fd - jd[i]);
    sums[b + 1] += jd[i] * jd[i];
  }
  Utilities::MPI::sum(
      ArrayView<const double>(sums, 4), mpi_communicator, ArrayView<double>(sums, 4));
  return {std::sqrt(sums[0] / std::max(sums[1], 1e-300)),
          std::sqrt(sums[2] / std::max(sums[3], 1e-300))};
}



void NonlocalSolver::set_initial_state(const DoFHandler<2>   &scalar_dofs,
                                       const LA::MPI::Vector &u,
                                       const double           strain_rate_floor)
{
  AssertThrow(scalar_dofs.get_fe().degree == fe.degree,
              ExcMessage("set_initial_state: the velocity must be a Q_k field of the same k."));
  const bool                           axisymmetric = geom == Geometry::axisymmetric;
  const Quadrature<2>                  nodes(fe.get_unit_support_points());
  FEValues<2>                          fv(map,
                 scalar_dofs.get_fe(),
                 nodes,
                 update_values | update_gradients | update_quadrature_points);
  const unsigned int                   n = fe.n_dofs_per_cell();
  std::vector<double>                  u_q(n);
  std::vector<Tensor<1, 2>>            du_q(n);
  LA::MPI::Vector                      owned(locally_owned, mpi_communicator);
  std::vector<types::global_dof_index> indices(n);
  // The two DoF handlers live on meshes made by the same generator: cells match one by one.
  auto scalar_cell = scalar_dofs.begin_active();
  for (const auto &cell : dofs.active_cell_iterators())
  {
    if (cell->is_locally_owned())
    {
      AssertThrow(scalar_cell->center().distance(cell->center()) < 1e-9 * cell->diameter(),
                  ExcMessage("set_initial_state: the meshes differ."));
      fv.reinit(scalar_cell);
      fv.get_function_values(u, u_q);
      fv.get_function_gradients(u, du_q);
      cell->get_dof_indices(indices);
      for (unsigned int k = 0; k < n; ++k)
        if (locally_owned.is_element(indices[k]))
        {
          if (fe.system_to_component_index(k).first == 0)
          {
            owned[indices[k]] = u_q[k];
            continue;
          }
          const Point<2> &x    = fv.quadrature_point(k);
          const double    gdot = 0.5 * shear_vector(axisymmetric, x, u_q[k], du_q[k]).norm();
          owned[indices[k]]    = fluidity.local_fluidity_of_rate(
              std::sqrt(gdot * gdot + strain_rate_floor * strain_rate_floor), pressure_function(x));
        }
    }
    ++scalar_cell;
  }
  owned.compress(VectorOperation::insert);
  nonzero_boundary_constraints.distribute(owned);
  project_positive(owned);
  present_solution   = owned;
  have_initial_state = true;
}



void NonlocalSolver::project_positive(LA::MPI::Vector &v) const
{
  // Q_k fluidity undershoots next to steep fronts; g < g_min would make eta = p/(2g) explode.
  const double floor = fluidity.floors().fluidity;
  for (const auto i : locally_owned)
    if (!u_dofs.is_element(i) && v[i] < floor)
      v[i] = floor;
  v.compress(VectorOperation::insert);
}



Torques NonlocalSolver::torques() const
{
  Torques         t;
  LA::MPI::Vector rhs(locally_owned, mpi_communicator), full(locally_owned, mpi_communicator);
  assemble(present_solution, Linearization::newton, false, rhs, full, nullptr);
  const bool   axisymmetric          = geom == Geometry::axisymmetric;
  const double factor                = axisymmetric ? 2.0 * M_PI : 1.0;
  std::tie(t.rotating, t.stationary) = reaction_weights.moments(full, factor, mpi_communicator);

  // Face integral factor int r^2 s . n dl with s = eta G(u).
  const FEValuesExtractors::Scalar u_ex(0), g_ex(1);
  const unsigned int               nq = fe.degree + 1;
  std::vector<double>              u_q(nq), g_q(nq);
  std::vector<Tensor<1, 2>>        du_q(nq);
  std::tie(t.rotating_flux, t.static_flux) = boundary_face_integrals(
      map,
      dofs,
      nq,
      rotating_ids,
      stationary_ids,
      factor,
      [&](const FEFaceValues<2> &fv)
      {
        fv[u_ex].get_function_values(present_solution, u_q);
        fv[u_ex].get_function_gradients(present_solution, du_q);
        fv[g_ex].get_function_values(present_solution, g_q);
        double sum = 0.0;
        for (unsigned int q = 0; q < nq; ++q)
        {
          const Point<2> &x = fv.quadrature_point(q);
          const double    r = volume_weight(axisymmetric, x);
          const auto      G = shear_vector(axisymmetric, x, u_q[q], du_q[q]);
          const auto      p = fluidity.evaluate(0.5 * G.norm(), g_q[q], pressure_function(x));
          sum += r * r * p.eta * (G * fv.normal_vector(q)) * fv.JxW(q);
        }
        return sum;
      },
      mpi_communicator);
  return t;
}



void NonlocalSolver::extract_fields(DoFHandler<2>   &scalar_dofs,
                                    LA::MPI::Vector &u,
                                    LA::MPI::Vector &g) const
{
  scalar_dofs.reinit(*tria);
  scalar_dofs.distribute_dofs(FE_Q<2>(fe.base_element(0).degree));
  const IndexSet  owned    = scalar_dofs.locally_owned_dofs();
  const IndexSet  relevant = DoFTools::extract_locally_relevant_dofs(scalar_dofs);
  LA::MPI::Vector u_owned(owned, mpi_communicator), g_owned(owned, mpi_communicator);

  const FiniteElement<2>              &scalar_fe = scalar_dofs.get_fe();
  const Quadrature<2>                  nodes(scalar_fe.get_unit_support_points());
  FEValues<2>                          fv(map, fe, nodes, update_values);
  const FEValuesExtractors::Scalar     u_ex(0), g_ex(1);
  std::vector<double>                  u_q(nodes.size()), g_q(nodes.size());
  std::vector<types::global_dof_index> scalar_indices(scalar_fe.n_dofs_per_cell());
  auto                                 scalar_cell = scalar_dofs.begin_active();
  for (const auto &cell : dofs.active_cell_iterators())
  {
    if (cell->is_locally_owned())
    {
      fv.reinit(cell);
      fv[u_ex].get_function_values(present_solution, u_q);
      fv[g_ex].get_function_values(present_solution, g_q);
      scalar_cell->get_dof_indices(scalar_indices);
      for (unsigned int k = 0; k < scalar_indices.size(); ++k)
        if (owned.is_element(scalar_indices[k]))
        {
          u_owned[scalar_indices[k]] = u_q[k];
          g_owned[scalar_indices[k]] = g_q[k];
        }
    }
    ++scalar_cell;
  }
  u_owned.compress(VectorOperation::insert);
  g_owned.compress(VectorOperation::insert);
  u.reinit(owned, relevant, mpi_communicator);
  g.reinit(owned, relevant, mpi_communicator);
  u = u_owned;
  g = g_owned;
}
} // namespace granflow::solver::nonlocal
