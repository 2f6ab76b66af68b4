// Nonlocal granular fluidity: pointwise model, planar shear with a nonlocal boundary layer
// against the analytic two-zone solution, mesh convergence of the split-bottom band width, and
// the ready parameter file.
#include "solver/nonlocal/fluidity_model.h"
#include "solver/nonlocal/nonlocal_run.h"
#include "solver/nonlocal/nonlocal_solver.h"
#include "solver/split_bottom_mesh.h"

#include "core/parameter_input.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/numerics/vector_tools.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

using namespace granflow;
using namespace granflow::solver::nonlocal;

namespace
{
rheology::RheologyParameters glass_beads(const double d)
{
  rheology::RheologyParameters r;
  r.model                      = "nonlocal";
  r.nonlocal.local_law         = "mu(I)";
  r.material.particle_diameter = d;
  r.material.particle_density  = 2000.0;
  return r;
}



/**
 * @brief Planar shear between plates y = 0 (at rest) and y = L (velocity V) at uniform shear
 * stress tau, pressure p1 for y < y1 (mu1 = tau/p1 > mu_s) and p2 for y > y1 (mu2 < mu_s):
 * g = g_loc1 + C1 cosh(y/xi1) below, g = C2 cosh((L - y)/xi2) above (exponential decay with
 * xi2 into the creeping zone), g and g' continuous, du/dy = 2 gdot = 2 mu g (DESIGN 2).
 */
struct TwoZoneShear
{
  double L, y1, p1, p2, rho, d, A, mu_s, b, delta0;

  struct Solution
  {
    double mu1, mu2, xi1, xi2, gl1, C1, C2;
  };

  Solution at(const double tau) const
  {
    Solution     s;
    const double k = 1.0 / (A * A * d * d);
    s.mu1          = tau / p1;
    s.mu2          = tau / p2;
    auto delta     = [&](double mu) { return std::sqrt(std::pow(mu - mu_s, 2) + delta0 * delta0); };
    s.xi1          = 1.0 / std::sqrt(delta(s.mu1) * k);
    s.xi2          = 1.0 / std::sqrt(delta(s.mu2) * k);
    s.gl1          = std::sqrt(p1 / (rho * d * d)) * (s.mu1 - mu_s) / (b * s.mu1);
    const double ch1 = std::cosh(y1 / s.xi1), sh1 = std::sinh(y1 / s.xi1);
    const double ch2 = std::cosh((L - y1) / s.xi2), sh2 = std::sinh((L - y1) / s.xi2);
    s.C2 = s.gl1 / (ch2 + sh2 * s.xi1 * ch1 / (s.xi2 * sh1));
    s.C1 = -s.C2 * sh2 * s.xi1 / (s.xi2 * sh1);
    return s;
  }
  double g(const Solution &s, const double y) const
  {
    return y < y1 ? s.gl1 + s.C1 * std::cosh(y / s.xi1) : s.C2 * std::cosh((L - y) / s.xi2);
  }
  double u(const Solution &s, const double y) const
  {
    auto lower = [&](double yy)
    { return 2.0 * s.mu1 * (s.gl1 * yy + s.C1 * s.xi1 * std::sinh(yy / s.xi1)); };
    if (y <= y1)
      return lower(y);
    return lower(y1) +
           2.0 * s.mu2 * s.C2 * s.xi2 * (std::sinh((L - y1) / s.xi2) - std::sinh((L - y) / s.xi2));
  }
  /** @brief tau that gives the plate velocity V (bisection; V grows with tau). */
  double stress_for(const double V) const
  {
    double lo = mu_s * p1 * (1.0 + 1e-9), hi = 0.6 * p1;
    for (int k = 0; k < 200; ++k)
    {
      const double mid              = 0.5 * (lo + hi);
      (u(at(mid), L) < V ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};
} // namespace



TEST(FluidityModel, LocalLimitAndGeneralizedStaticFriction)
{
  // g_loc is the inverse of the linearized local law: g_loc(mu_s + b I) = gdot / mu.
  const auto     rh = glass_beads(2.2e-3);
  FluidityFloors exact;
  exact.minimum_friction = 0.0;
  const FluidityModel m(rh, exact);
  const double        p = 200.0, I = 1e-3;
  const double        gdot = I * std::sqrt(p / 2000.0) / 2.2e-3;
  const double        b    = (0.6435 - 0.3819) / 0.278;
  const double        mu   = 0.3819 + b * I;
  const auto          x    = m.evaluate(gdot, gdot / mu, p);
  EXPECT_NEAR(x.mu, mu, 1e-3 * I);
  EXPECT_NEAR(x.g_loc, gdot / mu, 1e-3 * gdot / mu);
  EXPECT_NEAR(x.xi, 0.48 * 2.2e-3 / std::sqrt(b * I), 1e-3 * x.xi);
  EXPECT_DOUBLE_EQ(x.eta, p / (2.0 * x.g_eff));

  // Generalized local part: mu_s = mu_o f_p f_g f_c and b = (mu_inf - mu_o)/I_o f_p f_g f_c.
  auto rg               = rh;
  rg.nonlocal.local_law = "generalized";
  const FluidityModel mg(rg, FluidityFloors{});
  const double        d = 2.2e-3, pstar = p * d / 120.0, pg = p / (2000.0 * d * 9.81);
  const double        rest = (1.0 - std::sqrt(pstar / 0.9)) * (1.0 - 0.71 * std::exp(-pg / 1.19));
  const LocalPart     lp   = mg.local_part(p);
  EXPECT_NEAR(lp.mu_s, 0.16 * rest, 1e-12);
  EXPECT_NEAR(lp.b, (0.40 - 0.16) / 0.07 * rest, 1e-10);

  // Derivatives against central differences.
  const double h  = 1e-6;
  const auto   gp = m.evaluate(gdot, 1.01 * gdot / mu * (1.0 + h), p);
  const auto   gm = m.evaluate(gdot, 1.01 * gdot / mu * (1.0 - h), p);
  const auto   g0 = m.evaluate(gdot, 1.01 * gdot / mu, p);
  const double fd = (gp.reaction - gm.reaction) / (2.0 * h * 1.01 * gdot / mu);
  EXPECT_NEAR(g0.dF_dg + g0.dF_dmu * g0.dmu_dg, fd, 1e-5 * std::abs(fd));
}



TEST(NonlocalPlanar, BoundaryLayerAgainstAnalyticSolution)
{
  TwoZoneShear ex{0.01, 0.004, 100.0, 130.0, 2000.0, 1e-3, 0.48, 0.3819, 0.2616 / 0.278, 1e-8};
  const double tau_target = 40.0; // mu1 = 0.40 > mu_s, mu2 = 0.308 < mu_s
  const double V          = ex.u(ex.at(tau_target), ex.L);

  auto                     rh = glass_beads(ex.d);
  NonlocalSolverParameters prm;
  prm.friction_floor     = ex.delta0;
  prm.continuation_start = 1e-2;
  prm.tolerance          = 1e-10;
  FluidityFloors floors;
  floors.friction = ex.delta0;
  const FluidityModel model(rh, floors);

  NonlocalSolver     solver(MPI_COMM_WORLD, Geometry::planar, 2, model, prm, true);
  const double       hx = 5e-4;
  const unsigned int ny = 50; // y1 is a cell face
  dealii::GridGenerator::subdivided_hyper_rectangle(
      solver.triangulation(), {1u, ny}, dealii::Point<2>(0, 0), dealii::Point<2>(hx, ex.L), true);
  solver.set_boundary_velocity(
      [&](const dealii::Point<2> &x) { return x[1] > 0.5 * ex.L ? V : 0.0; }, {2, 3});
  solver.set_torque_boundaries({3}, {2});
  solver.set_pressure([&](const dealii::Point<2> &x) { return x[1] < ex.y1 ? ex.p1 : ex.p2; });
  solver.setup();
  const auto stats = solver.solve();
  EXPECT_TRUE(stats.converged);

  // Shear stress from the plate reaction (per unit depth, width hx).
  const double tau = solver.torques().rotating / hx;
  EXPECT_NEAR(tau, tau_target, 1e-3 * tau_target);

  dealii::DoFHandler<2>             scalar_dofs;
  granflow::solver::LA::MPI::Vector u, g;
  solver.extract_fields(scalar_dofs, u, g);
  const auto   s     = ex.at(tau_target);
  double       err_g = 0.0, err_u = 0.0;
  const double g_max = ex.g(s, 0.0);
  for (unsigned int k = 0; k <= 40; ++k)
  {
    const double           y = 1e-9 + (ex.L - 2e-9) * k / 40.0;
    const dealii::Point<2> x(0.5 * hx, y);
    err_g =
        std::max(err_g,
                 std::abs(dealii::VectorTools::point_value(solver.mapping(), scalar_dofs, g, x) -
                          ex.g(s, y)));
    err_u =
        std::max(err_u,
                 std::abs(dealii::VectorTools::point_value(solver.mapping(), scalar_dofs, u, x) -
                          ex.u(s, y)));
  }
  // Decay length in the creeping zone from two values of g: cosh((L-y)/xi2) ratio.
  const double ya = 0.006, yb = 0.008;
  const double ga = dealii::VectorTools::point_value(
      solver.mapping(), scalar_dofs, g, dealii::Point<2>(0.5 * hx, ya));
  const double gb = dealii::VectorTools::point_value(
      solver.mapping(), scalar_dofs, g, dealii::Point<2>(0.5 * hx, yb));
  // Solve cosh((L-ya)/xi)/cosh((L-yb)/xi) = ga/gb for xi by bisection.
  double lo = 1e-5, hi = 1e-1;
  for (int k = 0; k < 200; ++k)
  {
    const double mid        = std::sqrt(lo * hi);
    const double q          = std::cosh((ex.L - ya) / mid) / std::cosh((ex.L - yb) / mid);
    (q > ga / gb ? lo : hi) = mid;
  }
  const double xi_fit = std::sqrt(lo * hi);
  std::cout << "planar two-zone shear: tau " << tau << " Pa (exact " << tau_target
            << "), max |g - g_exact| / g_max " << err_g / g_max << ", max |u - u_exact| / V "
            << err_u / V << ", xi2 fitted " << xi_fit << " m (exact " << s.xi2 << " m), "
            << stats.newton_iterations << " Newton steps" << std::endl;
  EXPECT_LT(err_g / g_max, 1e-3);
  EXPECT_LT(err_u / V, 1e-3);
  EXPECT_NEAR(xi_fit, s.xi2, 1e-2 * s.xi2);
}



int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

/** @brief parameter_files/split_bottom_nonlocal.prm declared and read into @p prm, parsed. */
static granflow::solver::SolverParameters read_shipped_nonlocal(dealii::ParameterHandler &prm,
                                                                ParameterInput           &input)
{
  input.parameter_file =
      std::string(GRANFLOW_SOURCE_DIR) + "/parameter_files/split_bottom_nonlocal.prm";
  declare_nonlocal_solve_parameters(prm);
  read_parameters(prm, input);
  granflow::solver::SolverParameters p;
  p.parse_parameters(prm);
  return p;
}

TEST(NonlocalSplitBottom, JacobianAgainstFiniteDifferences)
{
  ParameterInput                     input;
  dealii::ParameterHandler           prm;
  granflow::solver::SolverParameters p = read_shipped_nonlocal(prm, input);
  p.mesh.split_refinements             = 0;
  NonlocalSolverParameters np;
  np.parse_parameters(prm);
  FluidityFloors floors = fluidity_floors(p.rheology, np);
  floors.friction       = 1e-3;
  const FluidityModel model(p.rheology, floors);
  NonlocalSolver      solver(MPI_COMM_WORLD, Geometry::axisymmetric, 2, model, np, true);
  granflow::solver::make_split_bottom_mesh(solver.triangulation(), p.geometry, p.mesh);
  const double f = p.rotation_frequency, Ro = p.geometry.outer_radius, Rs = p.geometry.split_radius;
  solver.set_boundary_velocity(
      [=](const dealii::Point<2> &x)
      {
        return (std::abs(x[0] - Ro) < 1e-12 || (x[1] < 1e-12 && x[0] > Rs)) ? 2 * M_PI * f * x[0]
                                                                            : 0.0;
      },
      {0, 1, 2, 3});
  const double H = p.geometry.filling_height;
  solver.set_pressure([=](const dealii::Point<2> &x) { return 2000 * 0.6 * 9.81 * (H - x[1]); });
  solver.setup();
  solver.set_initial_guess();
  for (const double eps : {1e-4, 1e-6})
  {
    const auto e = solver.jacobian_check(eps);
    std::cout << "Jacobian check eps " << eps << ": momentum " << e.first << ", fluidity "
              << e.second << std::endl;
  }
  const auto e = solver.jacobian_check(1e-5);
  EXPECT_LT(e.first, 1e-5);
  EXPECT_LT(e.second, 1e-5);
}

TEST(NonlocalSplitBottom, BandWidthMeshConvergence)
{
  // Three uniformly refined meshes: W (surface and mid-height) within 5 % of the finest.
  ParameterInput                     input;
  dealii::ParameterHandler           prm;
  granflow::solver::SolverParameters p = read_shipped_nonlocal(prm, input);
  p.output.write_fields                = false;
  p.output.quiet                       = true;
  std::vector<double> w_surface, w_mid, rc_surface, torque;
  for (unsigned int level = 0; level < 3; ++level)
  {
    p.mesh.global_refinements = level;
    p.output.directory = std::string(GRANFLOW_TEST_OUTPUT_DIR) + "/refine_" + std::to_string(level);
    const auto r       = solve_split_bottom_nonlocal(p, prm, input, MPI_COMM_WORLD);
    ASSERT_TRUE(r.statistics.converged);
    ASSERT_TRUE(r.bands.back().fit_ok);
    w_surface.push_back(r.bands.back().W);
    rc_surface.push_back(r.bands.back().R_c);
    w_mid.push_back(granflow::solver::interpolate_band(r.bands, 0.5 * p.geometry.filling_height).W);
    torque.push_back(r.torques.rotating);
    EXPECT_LT(r.torques.relative_imbalance(), 1e-6);
    std::cout << "level " << level << ": " << r.n_dofs << " DoFs, W(H) " << w_surface.back()
              << " m, W(H/2) " << w_mid.back() << " m, R_c(H) " << rc_surface.back()
              << " m, torque " << torque.back() << " N m" << std::endl;
  }
  for (unsigned int level = 0; level < 2; ++level)
  {
    EXPECT_NEAR(w_surface[level], w_surface[2], 0.05 * w_surface[2]);
    EXPECT_NEAR(w_mid[level], w_mid[2], 0.05 * w_mid[2]);
    EXPECT_NEAR(rc_surface[level], rc_surface[2], 0.05 * (w_surface[2]));
  }
  // A band of the nonlocal model: wide (many grains) and inside the cell above the split.
  EXPECT_GT(w_surface[2], 3.0 * p.rheology.material.particle_diameter);
  EXPECT_GT(rc_surface[2], p.geometry.inner_radius);
  EXPECT_LT(rc_surface[2], p.geometry.split_radius);
}
