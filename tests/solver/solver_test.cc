// Verification and regression tests of the continuum solver (solver/).
#include "core/atomic_file.h"
#include "core/csv_table.h"
#include "core/erf_profile_fit.h"
#include "core/input_error.h"
#include "core/parameter_input.h"
#include "solver/full_solver.h"
#include "solver/solver_parameters.h"
#include "solver/split_bottom_mesh.h"
#include "solver/split_bottom_run.h"
#include "solver/staged_viscosity.h"
#include "solver/swirl_solver.h"
#include "tests/solver/parameter_case.h"

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace granflow;
using namespace granflow::solver;

namespace
{
const std::string source_dir = GRANFLOW_SOURCE_DIR;
const std::string output_dir = GRANFLOW_TEST_OUTPUT_DIR;

/** @brief A coarse generated mesh: @p radial x @p vertical cells, @p split refinements at R_s. */
MeshParameters
coarse_mesh(const unsigned int radial, const unsigned int vertical, const unsigned int split)
{
  MeshParameters m;
  m.radial_cells      = radial;
  m.vertical_cells    = vertical;
  m.split_refinements = split;
  return m;
}

/** @brief u_theta of the ring at @p f rev/s: 2 pi f r on the outer wall and bottom r > R_s. */
std::function<double(const dealii::Point<2> &)> ring_wall_velocity(const CellGeometry &g,
                                                                   const double        f)
{
  const double R_s = g.split_radius;
  return [=](const dealii::Point<2> &x)
  {
    if (std::abs(x[0] - g.outer_radius) < 1e-12 || (std::abs(x[1]) < 1e-12 && x[0] > R_s))
      return 2.0 * M_PI * f * x[0];
    return 0.0;
  };
}

/** @brief Carreau shear thinning eta = (1 + (gdot/gc)^2)^((n-1)/2) with its gdot derivative. */
ViscosityFunction carreau(const double gc, const double power)
{
  return [=](const double gdot, double, const dealii::Point<2> &, double)
  {
    const double s = 1.0 + (gdot / gc) * (gdot / gc);
    const double e = std::pow(s, 0.5 * (power - 1.0));
    return ViscosityValue{e, e * (power - 1.0) / s * gdot / (gc * gc)};
  };
}

using test::Case; // a shipped parameter file, quiet, no field files, output in the build tree



double order(const double e_coarse, const double e_fine)
{
  return std::log(e_coarse / e_fine) / std::log(2.0);
}



/**
 * Record a convergence study as <dir>/convergence_<name>.csv (h, error per quantity, observed
 * order against the previous level) for the validation report; <dir> is
 * $GRANFLOW_CONVERGENCE_DIR if set, else the test output directory.
 */
void write_convergence(const std::string                      &name,
                       const std::vector<double>              &h,
                       const std::vector<std::string>         &quantities,
                       const std::vector<std::vector<double>> &errors)
{
  const char       *env = std::getenv("GRANFLOW_CONVERGENCE_DIR");
  const std::string dir = env && *env ? std::string(env) : output_dir;
  std::filesystem::create_directories(dir);
  std::ostringstream out;
  out << "level,h";
  for (const auto &q : quantities)
    out << ',' << q << "_error," << q << "_order";
  out << '\n' << std::setprecision(10);
  for (std::size_t k = 0; k < h.size(); ++k)
  {
    out << k << ',' << h[k];
    for (const auto &e : errors)
    {
      out << ',' << e[k] << ',';
      if (k > 0)
        out << order(e[k - 1], e[k]);
    }
    out << '\n';
  }
  write_file_atomically(dir + "/convergence_" + name + ".csv", out.str());
}



/** A swirl solver on the cell [1, 2] x [0, 1] (dimensionless) with uniform cells. */
std::unique_ptr<SwirlSolver> unit_cell_solver(const unsigned int radial_cells,
                                              const unsigned int vertical_cells)
{
  CellGeometry g;
  g.inner_radius   = 1.0;
  g.outer_radius   = 2.0;
  g.split_radius   = 1.5;
  g.filling_height = 1.0;
  MeshParameters m;
  m.radial_cells      = radial_cells;
  m.vertical_cells    = vertical_cells;
  m.radial_grading    = 1.0;
  m.vertical_grading  = 1.0;
  m.split_refinements = 0;
  NonlinearSolverParameters n;
  n.picard_iterations        = 0;
  n.continuation_start_floor = 0.0; // no continuation
  n.tolerance                = 1e-11;
  LinearSolverParameters l;
  l.relative_tolerance = 1e-12;
  return std::make_unique<SwirlSolver>(MPI_COMM_WORLD, g, m, n, l, true);
}
} // namespace



TEST(ErfProfileFit, RecoversKnownBand)
{
  std::vector<double> r, omega;
  for (int i = 0; i < 200; ++i)
  {
    r.push_back(0.0147 + (0.110 - 0.0147) * i / 199.0);
    // A small deterministic perturbation: the fit must still land on the true values.
    omega.push_back(0.49 + 0.51 * std::erf((r.back() - 0.0731) / 0.0087) +
                    1e-4 * std::sin(37.0 * i));
  }
  const ErfProfileFit fit = fit_erf_profile(r, omega);
  EXPECT_TRUE(fit.converged);
  EXPECT_NEAR(fit.A, 0.49, 1e-4);
  EXPECT_NEAR(fit.B, 0.51, 1e-4);
  EXPECT_NEAR(fit.R_c, 0.0731, 1e-6);
  EXPECT_NEAR(fit.W, 0.0087, 1e-6);
  EXPECT_LT(fit.rms, 1e-4);
}



// Cylindrical Couette flow, constant viscosity, no split: u = A r + B / r with u(R_i) = 0 and
// u(R_o) = R_o (unit angular velocity); top and bottom traction free (du/dz = 0 holds exactly).
TEST(SwirlSolver, CouetteConvergesWithThirdOrder)
{
  const double R_i = 1.0, R_o = 2.0;
  const double A = R_o * R_o / (R_o * R_o - R_i * R_i), B = -A * R_i * R_i;
  dealii::FunctionFromFunctionObjects<2> exact(
      {[=](const dealii::Point<2> &x) { return A * x[0] + B / x[0]; }});
  std::vector<double> errors, torque_errors;
  for (unsigned int level = 0; level < 5; ++level)
  {
    auto solver = unit_cell_solver(2u << level, 1u << level);
    solver->set_boundary_velocity([=](const dealii::Point<2> &x) { return A * x[0] + B / x[0]; },
                                  {boundary_id::inner_wall, boundary_id::outer_wall});
    solver->set_torque_boundaries({boundary_id::outer_wall}, {boundary_id::inner_wall});
    solver->set_viscosity(
        [](double, double, const dealii::Point<2> &, double) {
          return ViscosityValue{1.0, 0.0};
        },
        1e-4);
    solver->make_mesh();
    solver->solve();
    errors.push_back(solver->l2_error(exact));
    // Exact torque: 2 pi R^2 H s_rt with s_rt = eta (u_r - u/r) = -2 eta B / r^2, so
    // T = -4 pi eta B H (eta = H = 1).
    const Torques t = solver->torques();
    torque_errors.push_back(std::abs(t.rotating + 4.0 * M_PI * B) / (4.0 * M_PI * std::abs(B)));
    EXPECT_LT(torque_errors.back(), 1e-3);
    EXPECT_LT(t.relative_imbalance(), 1e-9);
  }
  EXPECT_LT(torque_errors.back(), 2e-6);
  std::vector<double> h;
  for (unsigned int level = 0; level < errors.size(); ++level)
    h.push_back((R_o - R_i) / (2u << level));
  write_convergence("couette", h, {"velocity_L2", "torque"}, {errors, torque_errors});
  for (unsigned int k = 1; k < torque_errors.size(); ++k)
    EXPECT_GE(order(torque_errors[k - 1], torque_errors[k]), 3.0);
  for (unsigned int k = 1; k < errors.size(); ++k)
  {
    std::cout << "Couette Q2: level " << k << " L2 error " << errors[k] << " order "
              << order(errors[k - 1], errors[k]) << std::endl;
    EXPECT_GE(order(errors[k - 1], errors[k]), 2.8);
  }
}



// Manufactured swirl with spatially varying viscosity eta = 1 + r + z and u = r^2 sin z:
// f = -[(1/r^2) d/dr(r^2 eta (u_r - u/r)) + d/dz(eta u_z)]
//   = -(r sin z + 3 eta sin z + r^2 cos z - eta r^2 sin z).
TEST(SwirlSolver, ManufacturedVariableViscosityConverges)
{
  auto u_exact = [](const dealii::Point<2> &x) { return x[0] * x[0] * std::sin(x[1]); };
  dealii::FunctionFromFunctionObjects<2> exact({u_exact});
  std::vector<double>                    errors;
  for (unsigned int level = 0; level < 4; ++level)
  {
    auto solver = unit_cell_solver(2u << level, 2u << level);
    solver->set_boundary_velocity(u_exact, {0, 1, 2, 3, 4});
    solver->set_viscosity(
        [](double, double, const dealii::Point<2> &x, double) {
          return ViscosityValue{1.0 + x[0] + x[1], 0.0};
        },
        1e-4);
    solver->set_body_force(
        [](const dealii::Point<2> &x)
        {
          const double r = x[0], z = x[1], eta = 1.0 + r + z;
          return -(r * std::sin(z) + 3.0 * eta * std::sin(z) + r * r * std::cos(z) -
                   eta * r * r * std::sin(z));
        });
    solver->make_mesh();
    solver->solve();
    errors.push_back(solver->l2_error(exact));
  }
  std::vector<double> h;
  for (unsigned int level = 0; level < errors.size(); ++level)
    h.push_back(1.0 / (2u << level));
  write_convergence("mms_swirl", h, {"velocity_L2"}, {errors});
  for (unsigned int k = 1; k < errors.size(); ++k)
  {
    std::cout << "MMS Q2: level " << k << " L2 error " << errors[k] << " order "
              << order(errors[k - 1], errors[k]) << std::endl;
    EXPECT_GE(order(errors[k - 1], errors[k]), 2.8);
  }
}



// Smooth shear thinning (Carreau, n = 0.3) in the split-bottom geometry: the assembled Jacobian
// equals the finite-difference derivative of the residual, and Newton converges quadratically.
TEST(SwirlSolver, JacobianAndQuadraticConvergence)
{
  CellGeometry              g;
  const MeshParameters      m = coarse_mesh(24, 8, 2);
  NonlinearSolverParameters n;
  n.picard_iterations        = 2;
  n.continuation_start_floor = 0.0;
  n.tolerance                = 1e-13;
  LinearSolverParameters l;
  l.relative_tolerance = 1e-12;
  SwirlSolver  solver(MPI_COMM_WORLD, g, m, n, l, true);
  const double f = 0.01;
  solver.set_boundary_velocity(ring_wall_velocity(g, f), {0, 1, 2, 3});
  solver.set_viscosity(carreau(0.01, 0.3), 1e-4);
  solver.make_mesh();
  const SolveStatistics stats = solver.solve();

  std::vector<double> residuals;
  for (const auto &rec : stats.history)
    if (rec.kind == "newton" || rec.kind == "converged")
      residuals.push_back(rec.residual);
  ASSERT_GE(residuals.size(), 3u);
  // Quadratic: in the asymptotic range log r_{k+1} / log r_k approaches 2.
  int quadratic_steps = 0;
  for (std::size_t k = 0; k + 1 < residuals.size(); ++k)
  {
    std::cout << "Newton residual " << residuals[k] << " -> " << residuals[k + 1] << std::endl;
    if (residuals[k] < 1e-2 && residuals[k + 1] > 1e-12)
    {
      EXPECT_GT(std::log(residuals[k + 1]) / std::log(residuals[k]), 1.8);
      ++quadratic_steps;
    }
  }
  EXPECT_GE(quadratic_steps, 1);
  EXPECT_LE(stats.newton_iterations, 8u);

  const double fd = solver.jacobian_check(1e-4, 1e-6);
  std::cout << "Jacobian vs finite difference: relative difference " << fd << std::endl;
  EXPECT_LT(fd, 1e-6);
}



// The generalized rheology: Jacobian at the converged dry state (the regularization and the
// viscosity bounds are part of the law; away from the clipping the derivative is exact).
TEST(SplitBottom, RheologyJacobianMatchesFiniteDifference)
{
  CellGeometry                 g;
  const MeshParameters         m = coarse_mesh(24, 8, 1);
  NonlinearSolverParameters    n;
  LinearSolverParameters       l;
  SwirlSolver                  solver(MPI_COMM_WORLD, g, m, n, l, true);
  rheology::RheologyParameters rh;
  rheology::Regularization     reg = rh.regularization;
  reg.strain_rate_floor            = 1e-2;
  const rheology::ShearViscosity visc(rh.material, rh.create_friction_law(), reg);
  solver.set_boundary_velocity(ring_wall_velocity(g, 0.01), {0, 1, 2, 3});
  solver.set_viscosity(
      [&](const double gdot, const double p, const dealii::Point<2> &, double)
      {
        const auto v = visc.evaluate(gdot, p);
        return ViscosityValue{v.eta, v.deta_dgdot};
      },
      1e-2);
  solver.set_pressure([&](const double z) { return 9.81 * 2000 * 0.6 * (0.04 - z); });
  solver.make_mesh();
  solver.solve();
  const double fd = solver.jacobian_check(1e-2, 1e-6);
  std::cout << "generalized rheology Jacobian vs finite difference: " << fd << std::endl;
  EXPECT_LT(fd, 1e-5);
}



// Full mode (u_r, u_theta, u_z, p_dyn) with the same Carreau law plus inertia (rho = 1200 at
// 0.5 rev/s, so the centrifugal, Coriolis and convective terms are not negligible) and a
// lithostatic pressure: the assembled Newton matrix equals the finite-difference derivative of
// the residual (the swirl check above, mirrored). The check holds at any state, so it is made
// after a few Newton steps whether or not they converged (this test is not about convergence;
// at 0.2 rev/s the split-bottom full-mode Newton stalls, see docs/testing.md). A dropped or
// mis-signed term of the linearization gives a relative difference of order 1e-2 or more.
TEST(FullSolver, JacobianMatchesFiniteDifference)
{
  CellGeometry              g;
  const MeshParameters      m = coarse_mesh(12, 4, 1);
  NonlinearSolverParameters n;
  n.picard_iterations        = 2;
  n.continuation_start_floor = 0.0;
  n.tolerance                = 1e-10;
  n.max_iterations           = 4;
  LinearSolverParameters l;
  l.relative_tolerance = 1e-12;
  FullSolver   solver(MPI_COMM_WORLD, g, m, n, l, true);
  const double f = 0.5;
  solver.set_boundary_velocity(ring_wall_velocity(g, f), {0, 1, 2, 3}, {4});
  solver.set_viscosity(carreau(0.01, 0.3), 1e-4);
  solver.set_pressure([&](const double z) { return 9.81 * 1200 * (0.04 - z); }, false);
  solver.set_density(1200.0);
  solver.make_mesh();
  try
  {
    solver.solve();
  }
  catch (const ComputationError &e)
  {
    std::cout << "(not converged in 4 Newton steps, as allowed here: " << e.what() << ")\n";
  }
  const double fd = solver.jacobian_check(1e-4, 1e-6);
  std::cout << "full-mode Jacobian vs finite difference: relative difference " << fd << std::endl;
  // Measured 7.9e-7 with the step relative to u (3.6e-6 since the linear tolerance applies to
  // each block: another state after 4 steps; 1.1e-4 when it was scaled by the whole
  // solution, p_dyn included). 1e-5: a missing or mis-signed convective, hoop or
  // viscosity-derivative term is expected at 1e-2 or more of the matrix.
  EXPECT_LT(fd, 1e-5);
}



// The generalized law (thesis coefficients, all five factors on, creep included) in full mode, on
// a 12 x 4 mesh of the calibration cell at 1 rev/s after 4 Newton steps, with the lithostatic and
// with the mechanical pressure (the latter exercises d eta_s / d p). The finite-difference
// derivative has a truncation error of order (h d(gdot) / gdot_0)^2: the law varies on the scale
// of the strain-rate floor gdot_0 = 1e-3 1/s, and a step of 1e-6 of the velocity changes gdot by
// ~1e-4 1/s on this mesh. So the difference is 5.8e-4 at a step of 1e-6 (of the kind once read
// as an inexact tangent), 5.9e-6 at 1e-7 and 5.9e-8 at 1e-8 (lithostatic; mechanical the same
// to two digits): it falls as h^2, which it does only if the Newton matrix is the exact
// derivative. Checked by breaking the tangent (at the state of an earlier linear tolerance,
// exact tangent 5.2e-8 / 6.8e-9 at 1e-8): without the d eta_s / d p term (mechanical pressure) the
// difference stays at 4.3e-7 at 1e-8 (ratio 2.3 from 1e-7 to 1e-8; at a step of 1e-6 it is
// 8.8e-5, below that of the exact tangent in the lithostatic case), with d eta_s / d gdot 0.1 %
// too large at 3.3e-4 and 4.1e-4, without it at 0.074 and 0.27.
namespace
{
/** @brief The calibration cell (R_i 30, R_s 85, R_o 110, H 30 mm) in full mode on a
 * @p radial x @p vertical mesh, the outer wall and the bottom outside R_s turning at @p f rev/s,
 * with the viscosity @p viscosity (stage floor as last argument) and the lithostatic (or, with
 * @p mechanical, the mechanical) pressure of a bed of density @p rho under @p gravity. */
template <class Viscosity>
std::unique_ptr<FullSolver> calibration_cell_full(const unsigned int               radial,
                                                  const unsigned int               vertical,
                                                  const NonlinearSolverParameters &n,
                                                  const double                     f,
                                                  const double                     rho,
                                                  const double                     gravity,
                                                  const bool                       mechanical,
                                                  const double                     floor,
                                                  const Viscosity                 &viscosity)
{
  CellGeometry g;
  g.inner_radius   = 0.030;
  g.split_radius   = 0.085;
  g.outer_radius   = 0.110;
  g.filling_height = 0.030;
  MeshParameters m;
  m.radial_cells      = radial;
  m.vertical_cells    = vertical;
  m.split_refinements = 1;
  LinearSolverParameters l;
  l.relative_tolerance = 1e-12;
  auto         solver  = std::make_unique<FullSolver>(MPI_COMM_WORLD, g, m, n, l, true);
  const double R_s = g.split_radius, H = g.filling_height, R_o = g.outer_radius;
  solver->set_boundary_velocity(
      [=](const dealii::Point<2> &x)
      {
        if (std::abs(x[0] - R_o) < 1e-12 || (std::abs(x[1]) < 1e-12 && x[0] > R_s))
          return 2.0 * M_PI * f * x[0];
        return 0.0;
      },
      {0, 1, 2, 3},
      {4});
  solver->set_viscosity(
      [viscosity](const double gdot, const double p, const dealii::Point<2> &, double stage)
      {
        const auto v = viscosity(gdot, p, stage);
        return ViscosityValue{v.eta, v.deta_dgdot, v.deta_dp};
      },
      floor);
  solver->set_pressure([=](const double z) { return gravity * rho * (H - z); }, mechanical);
  solver->set_density(rho);
  solver->make_mesh();
  return solver;
}
} // namespace



TEST(FullSolver, GeneralizedLawJacobianIsExact)
{
  NonlinearSolverParameters n;
  n.picard_iterations                = 2;
  n.continuation_start_floor         = 0.0;
  n.tolerance                        = 1e-10;
  n.max_iterations                   = 4;
  const double                 floor = 1e-3;
  rheology::RheologyParameters rh; // thesis coefficients, all factors on
  ASSERT_TRUE(rh.switches.creep && rh.switches.inertial && rh.switches.softness &&
              rh.switches.surface && rh.switches.cohesion);
  rh.regularization.strain_rate_floor = floor;
  const auto visc                     = std::make_shared<rheology::ShearViscosity>(
      rh.material, rh.create_friction_law(), rh.regularization);
  const double rho = rh.material.particle_density * rh.constant_volume_fraction;
  for (const bool mechanical : {false, true})
  {
    auto solver = calibration_cell_full(12,
                                        4,
                                        n,
                                        1.0,
                                        rho,
                                        rh.material.gravity,
                                        mechanical,
                                        floor,
                                        [visc](double gdot, double p, double)
                                        { return visc->evaluate(gdot, p); });
    try
    {
      solver->solve();
    }
    catch (const ComputationError &)
    {
      std::cout << "(not converged in 4 Newton steps, as allowed here)\n";
    }
    const double fd6 = solver->jacobian_check(floor, 1e-6);
    const double fd7 = solver->jacobian_check(floor, 1e-7);
    const double fd8 = solver->jacobian_check(floor, 1e-8);
    std::cout << (mechanical ? "mechanical" : "lithostatic")
              << " pressure: full-mode generalized-law Jacobian vs finite difference at steps "
                 "1e-6, 1e-7, 1e-8: "
              << fd6 << ", " << fd7 << ", " << fd8 << std::endl;
    // Measured 5.9e-8 (lithostatic and mechanical) at 1e-8, and a ratio of 100 per
    // decade of step (the h^2 truncation error; 50-200 allowed): an inexact tangent leaves a
    // step-independent difference and a ratio near 1. With the PETSc backend the 4 Newton steps
    // end at another state, where the mechanical case reads 1.9e-6, 1.9e-8 and then 5.9e-10
    // (per-block linear tolerance) or 1.7e-9 (balanced blocks): the last decade then meets the
    // round-off of the central difference (ratio 32 or 11), so the second ratio is asserted
    // only above 1e-8.
    EXPECT_LT(fd8, 1e-7);
    EXPECT_GT(fd6 / fd7, 50.0);
    EXPECT_LT(fd6 / fd7, 200.0);
    if (fd8 > 1e-8)
    {
      EXPECT_GT(fd7 / fd8, 50.0);
    }
  }
}



// Full mode with the generalized law and inertia (calibration cell, 24 x 8 mesh, 0.7 rev/s,
// rho = 1200 kg/m^3, floors 0.1 -> 1e-4 1/s) converges. The continuity rows of the residual are
// ~1e-5 of the momentum rows in the l2 norm; with the linear tolerance relative to the whole
// unbalanced right-hand side the divergence of the Newton update was left almost unsolved and
// the last stage stalled (60 steps, residual ratio 6.9e-6, exit as not converged). With the
// blocks balanced (pressure scaling s, FullSolver::pressure_scaling()): 22 Newton steps in all,
// 5 in the last stage, residual ratio 7.0e-12 (the same with s x 0.1 and s x 10; s x 0.01 needs
// 24 and 7; s x 1e-4, which is nearly the unbalanced system, stalls at 6.9e-6 as before).
TEST(FullSolver, GeneralizedLawWithInertiaConverges)
{
  NonlinearSolverParameters n;
  n.picard_iterations                = 2;
  n.continuation_start_floor         = 0.1;
  n.tolerance                        = 1e-10;
  n.max_iterations                   = 60;
  const double                 floor = 1e-4;
  rheology::RheologyParameters rh; // thesis coefficients, all factors on
  rh.regularization.strain_rate_floor = floor;
  // one law per continuation stage, as the solve command does
  const auto      staged = std::make_shared<StagedViscosity>(rh);
  const double    rho    = rh.material.particle_density * rh.constant_volume_fraction;
  auto            solver = calibration_cell_full(24,
                                      8,
                                      n,
                                      0.7,
                                      rho,
                                      rh.material.gravity,
                                      false,
                                      floor,
                                      [staged](double gdot, double p, double stage_floor)
                                      { return staged->at(stage_floor).evaluate(gdot, p); });
  SolveStatistics stats;
  ASSERT_NO_THROW(stats = solver->solve());
  unsigned int last_stage_steps = 0;
  for (const auto &rec : stats.history)
    if (rec.stage + 1 == stats.stages && rec.kind == "newton")
      ++last_stage_steps;
  std::cout << "full mode, generalized law with inertia: " << stats.newton_iterations
            << " Newton steps, " << last_stage_steps << " in the last stage, residual ratio "
            << stats.final_residual << ", " << stats.total_linear_iterations << " FGMRES iterations"
            << std::endl;
  EXPECT_TRUE(stats.converged);
  EXPECT_LT(stats.final_residual, 1e-10);
  EXPECT_LE(stats.newton_iterations, 30u); // measured 22
  EXPECT_LE(last_stage_steps, 8u);         // measured 5 (60, not converged, before)
  // measured 654 with the balanced blocks (the cost of solving both blocks)
  EXPECT_LE(stats.total_linear_iterations, 800u);
}


namespace
{
struct ReferenceBand
{
  double z, R_c, W;
};

std::vector<ReferenceBand> read_reference(const std::string &path)
{
  std::ifstream              in(path);
  std::vector<ReferenceBand> rows;
  std::string                line;
  while (std::getline(in, line))
  {
    if (line.empty() || line[0] == '#' || line[0] == 'z')
      continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    ReferenceBand      r;
    s >> r.z >> r.R_c >> r.W;
    rows.push_back(r);
  }
  return rows;
}
} // namespace



// Coarse split-bottom regression. The reference (tests/solver/data/split_bottom_dry_reference.csv)
// is the shear_band.csv of refinement level 3 of parameter_files/refinement_study.prm (61458
// cells, 246951 DoFs, 16x finer cells than here): the coarse mesh must reproduce the converged
// band within 0.5 mm at every height.
TEST(SplitBottom, CoarseRegressionAgainstFineReference)
{
  Case        c("refinement_study.prm", {}, "regression");
  SolveReport report = c.solve();
  const auto ref = read_reference(source_dir + "/tests/solver/data/split_bottom_dry_reference.csv");
  ASSERT_EQ(ref.size(), report.bands.size());
  for (std::size_t k = 0; k < ref.size(); ++k)
  {
    EXPECT_NEAR(report.bands[k].z, ref[k].z, 1e-12);
    EXPECT_NEAR(report.bands[k].R_c, ref[k].R_c, 0.5e-3) << "z = " << ref[k].z;
    EXPECT_NEAR(report.bands[k].W, ref[k].W, 0.5e-3) << "z = " << ref[k].z;
  }
}



// Physics of the default dry case (parameter_files/split_bottom_dry.prm, its own mesh).
TEST(SplitBottom, DryPhysicsSanity)
{
  Case        c("split_bottom_dry.prm", {}, "dry");
  SolveReport r = c.solve();
  const auto &b = r.bands;
  ASSERT_GE(b.size(), 30u);
  for (std::size_t k = 0; k + 1 < b.size(); ++k)
  {
    EXPECT_LT(b[k + 1].R_c, b[k].R_c) << "R_c must decrease with height, z = " << b[k].z;
    EXPECT_GT(b[k + 1].W, b[k].W) << "W must increase with height, z = " << b[k].z;
    EXPECT_TRUE(b[k].fit_ok);
  }
  // Surface band centre against the 5/2 law of Fenistein & van Hecke (thesis Eq. 7.4):
  // R_c(H) = R_s (1 - (H/R_s)^(5/2)) = 72.1 mm for H = 40 mm, R_s = 85 mm. This solve gives
  // 73.0 mm; 1.5 mm is about two of its band-centre cells there, while a wrong sign of the
  // curvature term or a rate-dependent shift of the band moves R_c(H) by several mm.
  const double H = 0.040, R_s = 0.085, five_halves = R_s * (1 - std::pow(H / R_s, 2.5));
  EXPECT_NEAR(b.back().R_c, five_halves, 1.5e-3);
  EXPECT_LT(r.torques.relative_imbalance(), 1e-3);
  EXPECT_GT(r.torques.rotating, 0.0);
  // The face integral (less accurate at the split singularity) agrees with the reactions.
  EXPECT_NEAR(r.torques.rotating_flux, r.torques.rotating, 0.01 * r.torques.rotating);
  EXPECT_TRUE(std::filesystem::exists(output_dir + "/dry/summary.json"));
  EXPECT_TRUE(std::filesystem::exists(output_dir + "/dry/shear_band.csv"));
  EXPECT_TRUE(std::filesystem::exists(output_dir + "/dry/convergence.csv"));
}



// omega_profiles.csv (z,r,omega = u_theta / r in rad/s) at z = 0, H/4, H/2, H: the bottom
// boundary values are 2 pi f outside the split and 0 inside, the outer wall rotates at all
// heights, and the erf fit of the H/2 profile gives the band centre of shear_band.csv.
TEST(SplitBottom, OmegaProfilesFile)
{
  Case        c("refinement_study.prm", {"Output/Radial samples=200"}, "omega_profiles");
  SolveReport r = c.solve();
  const auto  t = CsvTable::read(output_dir + "/omega_profiles/omega_profiles.csv");
  ASSERT_EQ(t.columns(), (std::vector<std::string>{"z", "r", "omega"}));
  const auto z = t.column("z"), rr = t.column("r"), omega = t.column("omega");
  ASSERT_EQ(t.n_rows(), 4u * 200u);
  const double        H = 0.040, R_i = 0.0147, R_s = 0.085, R_o = 0.110, d = 2.2e-3;
  const double        Omega = 2.0 * M_PI * 0.01;
  std::vector<double> r_mid, omega_mid;
  for (std::size_t k = 0; k < t.n_rows(); ++k)
  {
    ASSERT_GE(rr[k], R_i);
    ASSERT_LE(rr[k], R_o);
    if (z[k] == 0.0 && rr[k] > R_s + d) // rotating outer bottom
    {
      EXPECT_NEAR(omega[k], Omega, 1e-6 * Omega) << "r = " << rr[k];
    }
    if (z[k] == 0.0 && rr[k] < R_s - d) // static inner bottom
    {
      EXPECT_NEAR(omega[k], 0.0, 1e-6 * Omega) << "r = " << rr[k];
    }
    if (rr[k] > R_o - 1e-6) // rotating outer wall
    {
      EXPECT_NEAR(omega[k], Omega, 1e-6 * Omega) << "z = " << z[k];
    }
    if (std::abs(z[k] - 0.5 * H) < 1e-12)
    {
      r_mid.push_back(rr[k]);
      omega_mid.push_back(omega[k] / Omega);
    }
  }
  ASSERT_EQ(r_mid.size(), 200u);
  const ErfProfileFit fit = fit_erf_profile(r_mid, omega_mid);
  EXPECT_TRUE(fit.converged);
  EXPECT_NEAR(fit.R_c, interpolate_band(r.bands, 0.5 * H).R_c, 1e-4);
}



// Cohesion widens the band and moves it inward (thesis Ch. 4; Table 7.3 measures it for wet
// beads): the wet material of parameter_files/split_bottom_wet.prm (sigma = 0.02 N/m, mu_o =
// 0.15) against the dry one. On the next finer mesh (docs/validation.md, "The thesis cell, dry
// and wet") the band is 1.3 mm wider at H/2 and 1.6 mm wider at H, its centre 1.1 and 1.65 mm
// further in. Asserted: at least half of each (0.6 mm wider, 0.5 mm further in), so a cohesion
// correction without effect (f_c = 1 or Bo = 0 leaves only the small mu_o change) fails, as does
// a sign error; below H/2 the band must still not be narrower.
TEST(SplitBottom, CohesionWidensTheBandAndMovesItInward)
{
  Case         dry("refinement_study.prm", {}, "dry_coarse");
  Case         wet("refinement_study.prm",
           {"Rheology/Material/Surface tension=0.02", "Rheology/Friction/mu_o=0.15"},
           "wet_coarse");
  SolveReport  d = dry.solve(), w = wet.solve();
  const double H = dry.parameters.geometry.filling_height;
  for (const double z : {0.5 * H, H})
  {
    const auto bd = interpolate_band(d.bands, z), bw = interpolate_band(w.bands, z);
    std::cout << "z = " << z << ": W dry " << bd.W << " wet " << bw.W << ", R_c dry " << bd.R_c
              << " wet " << bw.R_c << std::endl;
    EXPECT_GT(bw.W - bd.W, 0.6e-3) << "z = " << z;
    EXPECT_LT(bw.R_c - bd.R_c, -0.5e-3) << "z = " << z;
  }
  for (const double z : {0.25 * H, 0.75 * H})
    EXPECT_GT(interpolate_band(w.bands, z).W, interpolate_band(d.bands, z).W) << "z = " << z;
}



// Shrinking the strain-rate floor 10x changes the band by much less than the mesh resolution.
TEST(SplitBottom, RegularizationConverges)
{
  Case a("refinement_study.prm", {}, "floor_1e-4");
  Case b("refinement_study.prm", {"Rheology/Regularization/Strain rate floor=1e-5"}, "floor_1e-5");
  SolveReport  ra = a.solve(), rb = b.solve();
  const double H = a.parameters.geometry.filling_height;
  for (const double z : {0.25 * H, 0.5 * H, H})
  {
    EXPECT_NEAR(interpolate_band(ra.bands, z).R_c, interpolate_band(rb.bands, z).R_c, 0.1e-3);
    EXPECT_NEAR(interpolate_band(ra.bands, z).W, interpolate_band(rb.bands, z).W, 0.1e-3);
  }
  EXPECT_NEAR(ra.torques.rotating, rb.torques.rotating, 1e-3 * ra.torques.rotating);
}



// The volume-fraction closure (Eq. 3.4) iterated with the lithostatic pressure.
TEST(SplitBottom, VolumeFractionClosureIterates)
{
  Case        c("refinement_study.prm", {"Rheology/Volume fraction/Model=closure"}, "closure");
  SolveReport r = c.solve();
  EXPECT_GE(r.pressure_iterations, 2u);
  // phi ~ phi_o (1 + p*/p_c*) ~ 0.65 > 0.6: a heavier bed than with the constant 0.6.
  EXPECT_GT(r.bottom_pressure, 9.81 * 2000 * 0.64 * 0.04);
  EXPECT_LT(r.bottom_pressure, 9.81 * 2000 * 0.66 * 0.04);
}



// A solve that cannot converge throws and leaves no result files that look valid.
TEST(SplitBottom, NonConvergenceLeavesNoResults)
{
  Case ok("refinement_study.prm", {}, "not_converged");
  ok.solve(); // an earlier valid run in the same directory
  Case c("refinement_study.prm", {"Nonlinear solver/Maximum iterations=1"}, "not_converged");
  try
  {
    c.solve();
    FAIL() << "expected a ComputationError";
  }
  catch (const ComputationError &e)
  {
    EXPECT_NE(std::string(e.what()).find("did not converge"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("Maximum iterations"), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(output_dir + "/not_converged/summary.json"));
  EXPECT_FALSE(std::filesystem::exists(output_dir + "/not_converged/shear_band.csv"));
  EXPECT_TRUE(std::filesystem::exists(output_dir + "/not_converged/failed_convergence.csv"));
}



// Full mode (u_r, u_theta, u_z, p_dyn), manufactured solution with all three velocity
// components, variable viscosity eta = 1 + r z, inertia (rho = 1, centrifugal and Coriolis
// terms) and a mass source; body force from tests/solver/mms_full.py (sympy). Taylor-Hood Q2-Q1:
// velocity L2 order 3, pressure L2 order 2.
TEST(FullSolver, ManufacturedSolutionConverges)
{
  auto u_exact = [](const dealii::Point<2> &x)
  {
    dealii::Tensor<1, 3> u;
    u[0] = std::sin(x[0]) * std::cos(x[1]);
    u[1] = x[0] * x[0] * std::sin(x[1]);
    u[2] = std::cos(x[0]) * std::exp(x[1]) / 3.0;
    return u;
  };
  auto p_exact = [](const dealii::Point<2> &x) { return std::sin(x[0] * x[1]) - std::sin(2.0); };
  std::vector<double> eu, ep;
  for (unsigned int level = 0; level < 4; ++level)
  {
    CellGeometry g;
    g.inner_radius   = 1.0;
    g.outer_radius   = 2.0;
    g.split_radius   = 1.5;
    g.filling_height = 1.0;
    MeshParameters m;
    m.radial_cells      = 2u << level;
    m.vertical_cells    = 2u << level;
    m.radial_grading    = 1.0;
    m.vertical_grading  = 1.0;
    m.split_refinements = 0;
    NonlinearSolverParameters n;
    n.picard_iterations        = 0;
    n.continuation_start_floor = 0.0;
    n.tolerance                = 1e-11;
    LinearSolverParameters l;
    l.relative_tolerance = 1e-12;
    FullSolver solver(MPI_COMM_WORLD, g, m, n, l, true);
    solver.set_boundary_velocity_vector(u_exact, {0, 1, 2, 3, 4});
    solver.set_viscosity(
        [](double, double, const dealii::Point<2> &x, double) {
          return ViscosityValue{1.0 + x[0] * x[1], 0.0, 0.0};
        },
        1e-4);
    solver.set_density(1.0);
    solver.set_body_force(
        [](const dealii::Point<2> &x)
        {
          const double         R = x[0], z = x[1];
          dealii::Tensor<1, 3> f;
          f[0] = (1.0 / 3.0) *
                 (pow(R, 2) * (-3 * pow(R, 3) * pow(sin(z), 2) +
                               R * (exp(z) + 3 * sin(z)) * sin(R) - 6 * z * cos(R) * cos(z) +
                               3 * z * cos(R * z) + (R * z + 1) * (exp(z) + 3 * cos(z)) * sin(R) +
                               (6 * R * z + 6) * sin(R) * cos(z) -
                               1.0 / 4.0 * (cos(2 * R - z) - cos(2 * R + z)) * exp(z) +
                               3 * sin(R) * cos(R) * pow(cos(z), 2)) -
                  6 * R * (R * z + 1) * cos(R) * cos(z) + (6 * R * z + 6) * sin(R) * cos(z)) /
                 pow(R, 2);
          f[1] = pow(R, 3) * z * sin(z) - pow(R, 3) * cos(z) +
                 (1.0 / 3.0) * pow(R, 2) * exp(z) * cos(R) * cos(z) + pow(R, 2) * sin(z) -
                 4 * R * z * sin(z) + (3.0 / 4.0) * R * (cos(R - 2 * z) - cos(R + 2 * z)) -
                 3 * sin(z);
          f[2] = (1.0 / 9.0) *
                 (R * (-6 * R * exp(z) * cos(R) + 9 * R * cos(R * z) +
                       3 * z * (exp(z) + 3 * sin(z)) * sin(R) - 6 * (R * z + 1) * exp(z) * cos(R) +
                       (3 * R * z + 3) * (exp(z) + 3 * sin(z)) * cos(R) +
                       exp(2 * z) * pow(cos(R), 2) - 3 * exp(z) * pow(sin(R), 2) * cos(z)) +
                  (3 * R * z + 3) * (exp(z) + 3 * sin(z)) * sin(R)) /
                 R;
          return f;
        });
    solver.set_mass_source(
        [](const dealii::Point<2> &x)
        {
          const double R = x[0], z = x[1];
          return ((1.0 / 3.0) * R * (exp(z) + 3 * cos(z)) * cos(R) + sin(R) * cos(z)) / R;
        });
    solver.make_mesh();
    solver.solve();
    const auto e = solver.l2_errors(u_exact, p_exact);
    eu.push_back(e[0]);
    ep.push_back(e[1]);
  }
  std::vector<double> h;
  for (unsigned int level = 0; level < eu.size(); ++level)
    h.push_back(1.0 / (2u << level));
  write_convergence("mms_full", h, {"velocity_L2", "pressure_L2"}, {eu, ep});
  for (unsigned int k = 1; k < eu.size(); ++k)
  {
    std::cout << "full MMS: level " << k << " velocity L2 " << eu[k] << " order "
              << order(eu[k - 1], eu[k]) << ", pressure L2 " << ep[k] << " order "
              << order(ep[k - 1], ep[k]) << std::endl;
    EXPECT_GE(order(eu[k - 1], eu[k]), 2.8);
    EXPECT_GE(order(ep[k - 1], ep[k]), 1.8);
  }
}



// At the thesis rotation rate 0.01 rps the secondary flow is negligible: swirl-only and full
// modes give the same band (within 1 %) and torque.
TEST(SplitBottom, SwirlAndFullModesAgree)
{
  Case        swirl("refinement_study.prm", {}, "mode_swirl");
  Case        full("refinement_study.prm", {"Mode=full"}, "mode_full");
  SolveReport s = swirl.solve(), f = full.solve();
  ASSERT_EQ(s.bands.size(), f.bands.size());
  for (std::size_t k = 0; k < s.bands.size(); ++k)
  {
    EXPECT_NEAR(f.bands[k].R_c, s.bands[k].R_c, 0.01 * s.bands[k].R_c) << s.bands[k].z;
    EXPECT_NEAR(f.bands[k].W, s.bands[k].W, 0.01 * s.bands[k].W) << s.bands[k].z;
  }
  EXPECT_NEAR(f.torques.rotating, s.torques.rotating, 0.01 * s.torques.rotating);
  EXPECT_LT(f.torques.relative_imbalance(), 1e-3);
  EXPECT_GT(f.n_dofs, 3 * s.n_dofs);
}



// Geometry checks name the parameter.
TEST(SolverParameters, GeometryValidation)
{
  for (const std::string bad : {"Geometry/Split radius=0.2",
                                "Geometry/Split radius=0.01",
                                "Geometry/Filling height=0",
                                "Geometry/Filling height=-0.01"})
  {
    const std::string name = bad.substr(0, bad.find('='));
    try
    {
      Case c("split_bottom_dry.prm", {bad}, "bad");
      FAIL() << bad << " was accepted";
    }
    catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}



// Under mpirun -np 2 (ctest solver_mpi_two_ranks): the distributed solve on 2 ranks gives the
// torque and band of the same solve on one rank (MPI_COMM_SELF) to 1e-8 relative. On one rank
// (the test ctest discovers) the world solve is the self solve, so it is compared with the stored
// reference instead: level 0 of `granflow refine parameter_files/refinement_study.prm
// --levels 2` (tests/solver/CMakeLists.txt, docs/validation.md): torque 1e-5 relative, band
// 1 um.
TEST(Mpi, TwoRanksEqualOneRank)
{
  const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  // the world size in the names: ctest runs this test on 1 and on 2 ranks, possibly at once
  const std::string ranks = std::to_string(n_ranks);
  Case              all("refinement_study.prm", {}, "mpi_world_np" + ranks);
  SolveReport       r_all = all.solve(MPI_COMM_WORLD);
  const double      H     = all.parameters.geometry.filling_height;
  if (n_ranks == 1)
  {
    EXPECT_NEAR(r_all.torques.rotating, 0.06080372412845702, 1e-5 * 0.0608);
    EXPECT_NEAR(interpolate_band(r_all.bands, 0.5 * H).R_c, 0.07569461911496479, 1e-6);
    EXPECT_NEAR(interpolate_band(r_all.bands, 0.5 * H).W, 0.011909909408915908, 1e-6);
    EXPECT_NEAR(r_all.bands.back().R_c, 0.07304084713921907, 1e-6);
    EXPECT_NEAR(r_all.bands.back().W, 0.01393117880299712, 1e-6);
    return;
  }
  Case self("refinement_study.prm", {}, "mpi_self_np" + ranks + "_rank" + std::to_string(rank));
  SolveReport r_self = self.solve(MPI_COMM_SELF);
  EXPECT_NEAR(
      r_all.torques.rotating, r_self.torques.rotating, 1e-8 * std::abs(r_self.torques.rotating));
  ASSERT_EQ(r_all.bands.size(), r_self.bands.size());
  for (std::size_t k = 0; k < r_all.bands.size(); ++k)
  {
    EXPECT_NEAR(r_all.bands[k].R_c, r_self.bands[k].R_c, 1e-8 * r_self.bands[k].R_c);
    EXPECT_NEAR(r_all.bands[k].W, r_self.bands[k].W, 1e-8 * r_self.bands[k].W);
  }
  std::cout << "ranks " << n_ranks << ": torque " << r_all.torques.rotating << " vs "
            << r_self.torques.rotating << std::endl;
}



int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
