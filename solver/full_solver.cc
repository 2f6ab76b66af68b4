#include "solver/full_solver.h"

#include "core/input_error.h"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/block_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <tuple>

namespace granflow::solver
{
using namespace dealii;

namespace
{
/** @brief The 4-component boundary function (u_r, u_theta, u_z, p). */
class VelocityFunction : public Function<2>
{
public:
  explicit VelocityFunction(std::function<Tensor<1, 3>(const Point<2> &)> f)
      : Function<2>(4)
      , f(std::move(f))
  {
  }
  double value(const Point<2> &x, const unsigned int c) const override
  {
    return c < 3 ? f(x)[c] : 0.0;
  }

private:
  std::function<Tensor<1, 3>(const Point<2> &)> f;
};



/** @brief Axisymmetric strain rate of shape function or field, ordering (r, theta, z). */
SymmetricTensor<2, 3>
strain_of_component(const unsigned int c, const double phi, const Tensor<1, 2> &g, const double r)
{
  SymmetricTensor<2, 3> D;
  if (c == 0)
  {
    D[0][0] = g[0];
    D[1][1] = phi / r;
    D[0][2] = 0.5 * g[1];
  }
  else if (c == 1)
  {
    D[0][1] = 0.5 * (g[0] - phi / r);
    D[1][2] = 0.5 * g[1];
  }
  else if (c == 2)
  {
    D[2][2] = g[1];
    D[0][2] = 0.5 * g[0];
  }
  return D;
}



double divergence_of_component(const unsigned int  c,
                               const double        phi,
                               const Tensor<1, 2> &g,
                               const double        r)
{
  return c == 0 ? g[0] + phi / r : (c == 2 ? g[1] : 0.0);
}



/**
 * @brief Upper block-triangular preconditioner (step-55 style): Schur complement approximated by
 * the 1/eta-weighted pressure mass matrix (CG + Jacobi), velocity block by GMRES + AMG to a loose
 * tolerance (the operator is nonsymmetric with inertia and the mechanical pressure).
 */
class BlockPreconditioner
{
public:
  BlockPreconditioner(const LA::MPI::BlockSparseMatrix  &system,
                      const LA::MPI::BlockSparseMatrix  &preconditioner,
                      const LA::MPI::PreconditionAMG    &amg,
                      const LA::MPI::PreconditionJacobi &jacobi,
                      const IndexSet                    &owned_u)
      : system(system)
      , preconditioner(preconditioner)
      , amg(amg)
      , jacobi(jacobi)
      , utmp(owned_u, system.get_mpi_communicator())
  {
  }

  void vmult(LA::MPI::BlockVector &dst, const LA::MPI::BlockVector &src) const
  {
    {
      SolverControl             control(1000, 1e-8 * src.block(1).l2_norm() + 1e-300);
      SolverCG<LA::MPI::Vector> cg(control);
      dst.block(1) = 0.0;
      cg.solve(preconditioner.block(1, 1), dst.block(1), src.block(1), jacobi);
      dst.block(1) *= -1.0;
    }
    system.block(0, 1).vmult(utmp, dst.block(1));
    utmp *= -1.0;
    utmp += src.block(0);
    if (inner_tolerance <= 0.0)
      amg.vmult(dst.block(0), utmp);
    else
    {
      SolverControl                control(200, inner_tolerance * utmp.l2_norm() + 1e-300);
      SolverGMRES<LA::MPI::Vector> gmres(control);
      dst.block(0) = 0.0;
      try
      {
        gmres.solve(system.block(0, 0), dst.block(0), utmp, amg);
      }
      catch (const SolverControl::NoConvergence &)
      {
        // A loose inner solve is enough: FGMRES absorbs the variation.
      }
      inner_iterations += control.last_step();
    }
  }

  mutable unsigned int inner_iterations = 0;
  /** @brief Relative tolerance of the inner velocity solve; <= 0: one AMG V-cycle. */
  double inner_tolerance = 0.0;

private:
  const LA::MPI::BlockSparseMatrix  &system, &preconditioner;
  const LA::MPI::PreconditionAMG    &amg;
  const LA::MPI::PreconditionJacobi &jacobi;
  mutable LA::MPI::Vector            utmp;
};



/**
 * @brief An operator with its pressure block scaled on both sides (ASPECT's pressure scaling,
 * S = diag(I, s I)): with multiply = true the block-balanced system S K S (the pressure unknown
 * is p / s, the continuity rows are multiplied by s: B and B^T are both scaled by s and the
 * saddle point stays symmetric); with multiply = false the preconditioner S^-1 P S^-1 of it,
 * which is exactly the upper block-triangular preconditioner of the balanced blocks (B^T by s,
 * Schur approximation s^2 M_p(1/eta)) written with the unscaled matrices.
 */
template <class Operator, bool multiply>
class PressureScaled
{
public:
  PressureScaled(const Operator &op, const double scaling)
      : op(op)
      , scaling(scaling)
  {
  }

  void vmult(LA::MPI::BlockVector &dst, const LA::MPI::BlockVector &src) const
  {
    if (tmp.size() != src.size())
      tmp.reinit(src, true);
    tmp = src;
    scale(tmp.block(1));
    op.vmult(dst, tmp);
    scale(dst.block(1));
  }

private:
  void scale(LA::MPI::Vector &pressure) const
  {
    if constexpr (multiply)
      pressure *= scaling;
    else
      pressure /= scaling;
  }

  const Operator              &op;
  const double                 scaling;
  mutable LA::MPI::BlockVector tmp;
};
using BalancedSystem         = PressureScaled<LA::MPI::BlockSparseMatrix, true>;
using BalancedPreconditioner = PressureScaled<BlockPreconditioner, false>;
} // namespace



FullSolver::FullSolver(MPI_Comm                         communicator,
                       const CellGeometry              &geometry_,
                       const MeshParameters            &mesh,
                       const NonlinearSolverParameters &nonlinear_,
                       const LinearSolverParameters    &linear_,
                       const bool                       quiet)
    : LocalRheologyDiscretization(communicator, quiet, geometry_, mesh, nonlinear_, linear_)
    , fe(FE_Q<2>(mesh.velocity_degree), 3, FE_Q<2>(mesh.velocity_degree - 1), 1)
{
  // R_i = 0 only with a mesh generator (a mesh file with the axis); checked in make_mesh().
  geometry.validate(true);
  if (mesh.velocity_degree < 2)
    throw InputError("Parameter 'Mesh/Velocity degree' = " + std::to_string(mesh.velocity_degree) +
                     " is out of range: full mode needs >= 2 (Taylor-Hood).");
}



void FullSolver::set_boundary_velocity(std::function<double(const Point<2> &)> swirl,
                                       const std::set<types::boundary_id>     &ids,
                                       const std::set<types::boundary_id>     &surface)
{
  set_boundary_velocity_vector(
      [swirl](const Point<2> &x)
      {
        Tensor<1, 3> u;
        u[1] = swirl(x);
        return u;
      },
      ids);
  surface_ids = surface;
}



void FullSolver::set_boundary_velocity_vector(std::function<Tensor<1, 3>(const Point<2> &)> u,
                                              const std::set<types::boundary_id>           &ids)
{
  prescribe_velocity(std::make_shared<VelocityFunction>(std::move(u)), ids);
  surface_ids.clear();
}



void FullSolver::set_pressure(std::function<double(double)> p, const bool mechanical)
{
  pressure_function   = std::move(p);
  mechanical_pressure = mechanical;
}



void FullSolver::set_density(const double rho)
{
  density = rho;
}



void FullSolver::set_body_force(std::function<Tensor<1, 3>(const Point<2> &)> force)
{
  body_force = std::move(force);
}



void FullSolver::set_mass_source(std::function<double(const Point<2> &)> source)
{
  mass_source = std::move(source);
}



void FullSolver::setup()
{
  dofs.distribute_dofs(fe);
  const std::vector<unsigned int> block_component{0, 0, 0, 1};
  DoFRenumbering::component_wise(dofs, block_component);
  const auto n_per_block            = DoFTools::count_dofs_per_fe_block(dofs, block_component);
  const types::global_dof_index n_u = n_per_block[0], n_p = n_per_block[1];

  const ComponentMask              velocity_mask(std::vector<bool>{true, true, true, false});
  const ComponentMask              uz_mask(std::vector<bool>{false, false, true, false});
  const ComponentMask              ut_mask(std::vector<bool>{false, true, false, false});
  const Functions::ZeroFunction<2> zero(4);

  // The pressure is fixed up to a constant: pin p_dyn = 0 at the corner (R_o, H).
  const Point<2>          corner(geometry.outer_radius, geometry.filling_height);
  types::global_dof_index pinned = numbers::invalid_dof_index;
  for (const auto &cell : dofs.active_cell_iterators())
    if (!cell->is_artificial())
      for (const unsigned int v : cell->vertex_indices())
        if (cell->vertex(v).distance(corner) < 1e-9 * geometry.outer_radius)
          pinned = cell->vertex_dof_index(v, 3);

  // Boundary DoFs and their torque weights r_i (of the u_theta component).
  make_constraints(
      velocity_mask,
      [&](AffineConstraints<double> &c)
      {
        for (const auto id : surface_ids)
          VectorTools::interpolate_boundary_values(map, dofs, id, zero, c, uz_mask);
        if (pinned != numbers::invalid_dof_index && !c.is_constrained(pinned))
          c.add_line(pinned);
      },
      ut_mask,
      [](const Point<2> &x) { return x[0]; });
  owned_partitioning    = {locally_owned.get_view(0, n_u), locally_owned.get_view(n_u, n_u + n_p)};
  relevant_partitioning = {locally_relevant.get_view(0, n_u),
                           locally_relevant.get_view(n_u, n_u + n_p)};

  BlockDynamicSparsityPattern dsp(relevant_partitioning);
  DoFTools::make_sparsity_pattern(dofs, dsp, zero_boundary_constraints, false);
  SparsityTools::distribute_sparsity_pattern(
      dsp, locally_owned, mpi_communicator, locally_relevant);
  system_matrix.reinit(owned_partitioning, dsp, mpi_communicator);
  preconditioner_matrix.reinit(owned_partitioning, dsp, mpi_communicator);

  present_solution.reinit(owned_partitioning, relevant_partitioning, mpi_communicator);
  system_rhs.reinit(owned_partitioning, mpi_communicator);
  full_residual.reinit(owned_partitioning, mpi_communicator);
  newton_update.reinit(owned_partitioning, mpi_communicator);
  have_solution = false;
}



void FullSolver::assemble(const LA::MPI::BlockVector &u,
                          const double                floor,
                          const Linearization         linearization,
                          const bool                  assemble_matrix,
                          LA::MPI::BlockVector       &rhs,
                          LA::MPI::BlockVector       &full) const
{
  const std::optional<dealii::TimerOutput::Scope> timing = timed_section(timer, "assembly");
  auto &matrix = const_cast<LA::MPI::BlockSparseMatrix &>(system_matrix);
  auto &pmat   = const_cast<LA::MPI::BlockSparseMatrix &>(preconditioner_matrix);
  if (assemble_matrix)
  {
    matrix = 0.0;
    pmat   = 0.0;
  }
  rhs  = 0.0;
  full = 0.0;

  const QGauss<2>    quadrature(fe.degree + 1);
  FEValues<2>        fv(map,
                 fe,
                 quadrature,
                 update_values | update_gradients | update_quadrature_points | update_JxW_values);
  const unsigned int n  = fe.n_dofs_per_cell();
  const unsigned int nq = quadrature.size();

  FullMatrix<double>                     cell_matrix(n, n), cell_pmat(n, n);
  Vector<double>                         cell_residual(n), cell_rhs(n);
  std::vector<types::global_dof_index>   indices(n);
  std::vector<Vector<double>>            values(nq, Vector<double>(4));
  std::vector<std::vector<Tensor<1, 2>>> grads(nq, std::vector<Tensor<1, 2>>(4));
  std::vector<SymmetricTensor<2, 3>>     D_phi(n);
  std::vector<double>                    div_phi(n), phi(n);
  std::vector<unsigned int>              comp(n);
  std::vector<Tensor<1, 2>>              grad_phi(n);
  for (unsigned int i = 0; i < n; ++i)
    comp[i] = fe.system_to_component_index(i).first;
  const bool inertia = linearization != Linearization::newtonian && density > 0.0;

  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      fv.reinit(cell);
      fv.get_function_values(u, values);
      fv.get_function_gradients(u, grads);
      cell_matrix   = 0.0;
      cell_pmat     = 0.0;
      cell_residual = 0.0;
      for (unsigned int q = 0; q < nq; ++q)
      {
        const Point<2>       &x  = fv.quadrature_point(q);
        const double          r  = x[0];
        const double          rw = r * fv.JxW(q);
        SymmetricTensor<2, 3> D;
        double                div = 0.0;
        for (unsigned int c = 0; c < 3; ++c)
        {
          D += strain_of_component(c, values[q](c), grads[q][c], r);
          div += divergence_of_component(c, values[q](c), grads[q][c], r);
        }
        const double p_dyn = values[q](3);
        const double gdot  = std::sqrt(0.5 * (D * D)); // Eq. 2.4

        ViscosityValue v;
        double         p_rheo = pressure_function(x[1]);
        if (mechanical_pressure)
          p_rheo += p_dyn;
        const bool p_clamped = p_rheo < 0.0;
        p_rheo               = std::max(p_rheo, 0.0);
        if (linearization == Linearization::newtonian)
          v.eta = 1.0;
        else
          v = viscosity(gdot, p_rheo, x, floor);
        double dcoef = 0.0, dpcoef = 0.0;
        if (linearization == Linearization::newton)
        {
          if (gdot > 1e-300)
          {
            double deta = v.deta_dgdot;
            if (v.eta + deta * gdot < 0.0) // Fraters et al. 2019
              deta = -0.9 * v.eta / gdot;
            dcoef = deta / gdot; // d(2 eta D) = ... + 2 eta' D (D:dD)/(2 gdot)
          }
          if (mechanical_pressure && !p_clamped)
            dpcoef = v.deta_dp;
        }

        // Velocity, convection (u.grad)u in cylindrical components.
        const double ur = values[q](0), ut = values[q](1), uz = values[q](2);
        Tensor<1, 3> conv;
        if (inertia)
        {
          conv[0] = ur * grads[q][0][0] + uz * grads[q][0][1] - ut * ut / r;
          conv[1] = ur * grads[q][1][0] + uz * grads[q][1][1] + ur * ut / r;
          conv[2] = ur * grads[q][2][0] + uz * grads[q][2][1];
        }
        const Tensor<1, 3> f      = body_force ? body_force(x) : Tensor<1, 3>();
        const double       source = mass_source ? mass_source(x) : 0.0;

        for (unsigned int i = 0; i < n; ++i)
        {
          phi[i]      = fv.shape_value(i, q);
          grad_phi[i] = fv.shape_grad(i, q);
          if (comp[i] < 3)
          {
            D_phi[i]   = strain_of_component(comp[i], phi[i], grad_phi[i], r);
            div_phi[i] = divergence_of_component(comp[i], phi[i], grad_phi[i], r);
          }
        }
        for (unsigned int i = 0; i < n; ++i)
        {
          const unsigned int ci = comp[i];
          double             R  = 0.0;
          if (ci < 3)
            R = 2.0 * v.eta * (D * D_phi[i]) - p_dyn * div_phi[i] +
                (density * conv[ci] - f[ci]) * phi[i];
          else
            R = -(div - source) * phi[i];
          cell_residual(i) += R * rw;
          if (!assemble_matrix)
            continue;
          const double DDi = ci < 3 ? D * D_phi[i] : 0.0;
          for (unsigned int j = 0; j < n; ++j)
          {
            const unsigned int cj = comp[j];
            double             J  = 0.0;
            if (ci < 3 && cj < 3)
            {
              J = 2.0 * v.eta * (D_phi[j] * D_phi[i]) + dcoef * (D * D_phi[j]) * DDi;
              if (inertia)
              {
                // d[(u.grad)u]_ci in direction phi_j e_cj.
                const double pj = phi[j];
                const auto  &gj = grad_phi[j];
                double       dc = 0.0;
                // (u.grad) du
                if (ci == cj)
                  dc += ur * gj[0] + uz * gj[1];
                // (du.grad) u
                if (cj == 0)
                  dc += pj * grads[q][ci][0];
                if (cj == 2)
                  dc += pj * grads[q][ci][1];
                // hoop terms
                if (ci == 0 && cj == 1)
                  dc += -2.0 * ut * pj / r;
                if (ci == 1 && cj == 0)
                  dc += ut * pj / r;
                if (ci == 1 && cj == 1)
                  dc += ur * pj / r;
                J += density * dc * phi[i];
              }
            }
            else if (ci < 3 && cj == 3)
              J = -phi[j] * div_phi[i] + 2.0 * dpcoef * phi[j] * DDi;
            else if (ci == 3 && cj < 3)
              J = -phi[i] * div_phi[j];
            cell_matrix(i, j) += J * rw;
            if (ci == 3 && cj == 3)
              cell_pmat(i, j) += phi[i] * phi[j] / v.eta * rw;
          }
        }
      }
      cell->get_dof_indices(indices);
      for (unsigned int i = 0; i < n; ++i)
        cell_rhs(i) = -cell_residual(i);
      if (assemble_matrix)
      {
        zero_boundary_constraints.distribute_local_to_global(
            cell_matrix, cell_rhs, indices, matrix, rhs);
        zero_boundary_constraints.distribute_local_to_global(cell_pmat, indices, pmat);
      }
      else
        zero_boundary_constraints.distribute_local_to_global(cell_rhs, indices, rhs);
      hanging_constraints.distribute_local_to_global(cell_residual, indices, full);
    }
  if (assemble_matrix)
  {
    matrix.compress(VectorOperation::add);
    pmat.compress(VectorOperation::add);
  }
  rhs.compress(VectorOperation::add);
  full.compress(VectorOperation::add);
}



unsigned int FullSolver::solve_linear(LA::MPI::BlockVector       &x,
                                      const LA::MPI::BlockVector &b,
                                      const double                forcing,
                                      const double                absolute_tolerance)
{
  const std::optional<dealii::TimerOutput::Scope> timing = timed_section(timer, "linear solve");
  x                                                      = 0.0;
  // Block balance: the continuity rows [m^3/s] are ~1e-5 of the momentum rows [N] in the l2
  // norm. FGMRES solves the balanced system S K S y = S b, x = S y (S = diag(I, s), s =
  // pressure_scaling()), so that one tolerance relative to the whole right-hand side solves the
  // momentum balance and the divergence of the Newton update alike; relative to the unbalanced
  // whole the divergence was left almost unsolved and the Newton direction stalled the
  // full-model predictions (docs/validation.md, "Calibrated prediction"). The preconditioner is
  // the same operator (S^-1 P S^-1); only the norm FGMRES minimizes and stops on is balanced.
  const double         scaling = pressure_scaling();
  LA::MPI::BlockVector balanced_b(b);
  balanced_b.block(1) *= scaling;
  // Eisenstat-Walker-type forcing: loose early, 'Relative tolerance' near convergence; never
  // below what the Newton criterion can see (on fine meshes the relative tolerance of the last
  // step asks for a residual below round-off and FGMRES stagnates). The factor is that of the
  // unbalanced right-hand side and applies to the balanced one.
  const double whole  = b.l2_norm();
  const double factor = std::max({linear.relative_tolerance,
                                  std::min(1e-3, forcing),
                                  whole > 0.0 ? absolute_tolerance / whole : 0.0});

  SolverControl control(linear.max_iterations, std::max(factor * balanced_b.l2_norm(), 1e-300));

  LA::MPI::PreconditionAMG                 amg;
  LA::MPI::PreconditionAMG::AdditionalData data;
#ifdef GRANFLOW_LA_PETSC
  data.symmetric_operator = false;
#else
  std::vector<std::vector<bool>> constant_modes;
  DoFTools::extract_constant_modes(
      dofs, ComponentMask(std::vector<bool>{true, true, true, false}), constant_modes);
  data.constant_modes        = constant_modes;
  data.elliptic              = true;
  data.higher_order_elements = true;
  // Chebyshev of degree 4 (ML's default smoother; degree 2 before): on the graded split-bottom
  // mesh FGMRES needs 19 instead of 31 iterations per solve at 2e5 DoFs (docs/performance.md).
  // Aggregation thresholds 0.001 and 0.1, a W-cycle, symmetric Gauss-Seidel and an inner GMRES
  // solve to 1e-2 were tried there and helped less or not at all.
  data.smoother_sweeps       = 4;
  data.aggregation_threshold = 0.02;
#endif
  amg.initialize(system_matrix.block(0, 0), data);
  LA::MPI::PreconditionJacobi jacobi;
  jacobi.initialize(preconditioner_matrix.block(1, 1));
  BlockPreconditioner preconditioner(
      system_matrix, preconditioner_matrix, amg, jacobi, owned_partitioning[0]);

  try
  {
    SolverFGMRES<LA::MPI::BlockVector> fgmres(
        control, SolverFGMRES<LA::MPI::BlockVector>::AdditionalData(100));
    fgmres.solve(BalancedSystem(system_matrix, scaling),
                 x,
                 balanced_b,
                 BalancedPreconditioner(preconditioner, scaling));
    x.block(1) *= scaling;
  }
  catch (const SolverControl::NoConvergence &e)
  {
    std::ostringstream msg;
    msg << "the linear solver (FGMRES with the block preconditioner) did not reach the "
           "relative tolerance "
        << linear.relative_tolerance << " within " << e.last_step << " iterations (residual "
        << e.last_residual
        << "). Try a larger 'Linear solver/Maximum iterations', a looser 'Linear "
           "solver/Relative tolerance' or a larger 'Rheology/Regularization/Strain rate "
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



SolveStatistics FullSolver::solve(const bool warm_start)
{
  // The step only has to bring the residual below the stage criterion: ask for a tenth of it
  // in units of the boundary reactions; a non-finite residual ends the stage at once.
  ContinuationOptions options;
  options.name                        = "Newton (full mode)";
  options.absolute_tolerance_fraction = 0.1;
  options.stop_before_non_finite_step = true;
  return solve_stages(warm_start, options, "FullSolver");
}



Torques FullSolver::torques() const
{
  Torques t;
  std::tie(t.rotating, t.stationary) = reaction_moments(2.0 * M_PI);
  // The face integral is the swirl solver's diagnostic; here the reactions are reported twice.
  t.rotating_flux = t.rotating;
  t.static_flux   = t.stationary;
  return t;
}



std::array<double, 2>
FullSolver::l2_errors(const std::function<Tensor<1, 3>(const Point<2> &)> &velocity,
                      const std::function<double(const Point<2> &)>       &pressure) const
{
  const QGauss<2> quadrature(fe.degree + 2);
  FEValues<2> fv(map, fe, quadrature, update_values | update_quadrature_points | update_JxW_values);
  std::vector<Vector<double>> values(quadrature.size(), Vector<double>(4));
  double                      eu = 0.0, ep = 0.0;
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      fv.reinit(cell);
      fv.get_function_values(present_solution, values);
      for (unsigned int q = 0; q < quadrature.size(); ++q)
      {
        const Point<2>    &x  = fv.quadrature_point(q);
        const Tensor<1, 3> ue = velocity(x);
        const double       rw = x[0] * fv.JxW(q);
        for (unsigned int c = 0; c < 3; ++c)
          eu += (values[q](c) - ue[c]) * (values[q](c) - ue[c]) * rw;
        ep += (values[q](3) - pressure(x)) * (values[q](3) - pressure(x)) * rw;
      }
    }
  return {{std::sqrt(Utilities::MPI::sum(eu, mpi_communicator)),
           std::sqrt(Utilities::MPI::sum(ep, mpi_communicator))}};
}



void FullSolver::extract_swirl(DoFHandler<2> &scalar_dofs, LA::MPI::Vector &u_theta) const
{
  const FE_Q<2> scalar_fe(mesh_parameters.velocity_degree);
  scalar_dofs.reinit(*tria);
  scalar_dofs.distribute_dofs(scalar_fe);
  const IndexSet     owned    = scalar_dofs.locally_owned_dofs();
  const IndexSet     relevant = DoFTools::extract_locally_relevant_dofs(scalar_dofs);
  LA::MPI::Vector    tmp(owned, mpi_communicator);
  const unsigned int n = scalar_fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> scalar_indices(n), system_indices(fe.n_dofs_per_cell());
  Vector<double>                       cell_values(fe.n_dofs_per_cell());
  auto                                 scalar_cell = scalar_dofs.begin_active();
  for (const auto &cell : dofs.active_cell_iterators())
  {
    if (cell->is_locally_owned())
    {
      cell->get_dof_values(present_solution, cell_values);
      scalar_cell->get_dof_indices(scalar_indices);
      for (unsigned int i = 0; i < n; ++i)
        if (owned.is_element(scalar_indices[i]))
          tmp[scalar_indices[i]] = cell_values(fe.component_to_system_index(1, i));
    }
    ++scalar_cell;
  }
  tmp.compress(VectorOperation::insert);
  u_theta.reinit(owned, relevant, mpi_communicator);
  u_theta = tmp;
}



double FullSolver::pressure_scaling() const
{
  // s^2 = (geometric mean of diag A) / (geometric mean of diag M_p(1/eta)) over the
  // unconstrained rows: diag A ~ eta r and diag M_p ~ r h^2 / eta, so s ~ eta_ref / h_ref
  // (ASPECT's reference viscosity / length scale) with eta_ref the geometric mean of the
  // viscosity of the present linearization (eleven decades in the last continuation stage) and
  // h_ref that of the cell sizes; then s M_p s ~ A and the continuity rows s B du ~ A du.
  const auto &A       = system_matrix.block(0, 0);
  const auto &M       = preconditioner_matrix.block(1, 1);
  const auto  n_u     = A.m();
  double      sums[4] = {0.0, 0.0, 0.0, 0.0}; // log-sums and counts of the two blocks
  for (const auto i : owned_partitioning[0])
    if (!zero_boundary_constraints.is_constrained(i))
    {
      const double d = std::abs(A.diag_element(i));
      if (d > 0.0)
      {
        sums[0] += std::log(d);
        sums[1] += 1.0;
      }
    }
  for (const auto i : owned_partitioning[1])
    if (!zero_boundary_constraints.is_constrained(n_u + i))
    {
      const double d = std::abs(M.diag_element(i));
      if (d > 0.0)
      {
        sums[2] += std::log(d);
        sums[3] += 1.0;
      }
    }
  Utilities::MPI::sum(
      ArrayView<const double>(sums, 4), mpi_communicator, ArrayView<double>(sums, 4));
  if (sums[1] == 0.0 || sums[3] == 0.0)
    return 1.0;
  return std::exp(0.5 * (sums[0] / sums[1] - sums[2] / sums[3]));
}



double FullSolver::jacobian_check(const double floor, const double epsilon) const
{
  // Step relative to the velocity (block 0): p_dyn in Pa is orders of magnitude larger and
  // would make the step, and the truncation error where gdot is small, that much larger.
  return check_jacobian(floor, epsilon, present_solution.block(0).linfty_norm());
}
} // namespace granflow::solver
