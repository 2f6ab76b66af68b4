// The planar (linear) split-bottom cell of Ch. 6 (Fig. 6.1): Newtonian verification against the
// conformal-map strip solution with measured convergence order, symmetry and widening of the
// granular band, and liquid migration (Eq. 6.1) driven by the solved planar flow.
#include "core/input_error.h"
#include "core/parameter_input.h"
#include "solver/planar_mesh.h"
#include "solver/planar_run.h"
#include "solver/solver_parameters.h"
#include "solver/swirl_solver.h"
#include "tests/solver/parameter_case.h"

#ifdef GRANFLOW_PLANAR_WITH_MIGRATION
#include "solver/migration/liquid_front.h"
#include "solver/migration/migration_parameters.h"
#include "solver/migration/migration_problem.h"
#include "solver/migration/migration_run.h"
#include "solver/migration/shear_rate_profile.h"
#endif

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/numerics/vector_tools_point_value.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

using namespace granflow;
using namespace granflow::solver;

namespace
{
const std::string source_dir = GRANFLOW_SOURCE_DIR;
const std::string output_dir = GRANFLOW_TEST_OUTPUT_DIR;

/**
 * Strip 0 < z < H, bottom v_y = sign(x) V/2, stress-free top, constant viscosity. Reflecting
 * about z = H gives the strip 0 < z < 2H with v = sign(x) V/2 on both edges; w = exp(pi zeta /
 * (2H)), zeta = x + i z, maps it onto the upper half plane with v = +V/2 on |Re w| > 1 and -V/2 on
 * |Re w| < 1, where the harmonic solution is V/2 - (V/pi) arg((w - 1)/(w + 1)). With
 * (w - 1)/(w + 1) = tanh(pi zeta / (4H)) this is v = (V/pi) arctan(sinh(pi x/(2H)) / sin(pi
 * z/(2H))).
 */
class StripSolution : public dealii::Function<2>
{
public:
  StripSolution(const double V, const double H)
      : V(V)
      , H(H)
  {
  }

  double value(const dealii::Point<2> &p, const unsigned int = 0) const override
  {
    const double s = std::sin(M_PI * p[1] / (2 * H));
    if (s <= 0.0) // on the bottom: the wall data (0 at the split vertex)
      return p[0] == 0.0 ? 0.0 : std::copysign(0.5 * V, p[0]);
    return V / M_PI * std::atan(std::sinh(M_PI * p[0] / (2 * H)) / s);
  }

private:
  double V, H;
};



using test::Case; // a shipped parameter file, quiet, no field files, output in the build tree

// A coarser planar Table 6.1 cell for the tests (the ready file is finer).
const std::vector<std::string> coarse{"Mesh/Radial cells=32",
                                      "Mesh/Vertical cells=10",
                                      "Mesh/Global refinements=0",
                                      "Output/Write fields=false"};
} // namespace



TEST(PlanarNewtonian, ConformalMapStripSolutionConverges)
{
  // Table 6.1 cell; the side walls carry the strip solution (-> +-V/2 far from the split), so the
  // discrete problem has the strip solution as its exact solution.
  PlanarCellGeometry  geo;
  const double        V = geo.wall_velocity, H = geo.height;
  const StripSolution exact(V, H);
  MeshParameters      mesh;
  mesh.radial_cells      = 16;
  mesh.vertical_cells    = 4;
  mesh.radial_grading    = 1.15;
  mesh.vertical_grading  = 1.0;
  mesh.split_refinements = 2;
  NonlinearSolverParameters nonlinear;
  nonlinear.continuation_start_floor = 1.0; // no continuation: the viscosity is constant
  nonlinear.picard_iterations        = 0;
  nonlinear.tolerance                = 1e-10;
  LinearSolverParameters linear;
  linear.type               = "direct";
  linear.relative_tolerance = 1e-12;

  std::vector<double> errors_all, errors_away, h;
  for (unsigned int level = 0; level < 4; ++level)
  {
    mesh.global_refinements = level;
    SwirlSolver solver(
        MPI_COMM_WORLD,
        SwirlSolver::CoordinateSystem::cartesian,
        [&](dealii::Triangulation<2> &t) { make_planar_split_bottom_mesh(t, geo, mesh); },
        mesh,
        nonlinear,
        linear,
        true);
    namespace id = planar_boundary_id;
    solver.set_boundary_velocity(
        [&](const dealii::Point<2> &x)
        { return std::abs(x[1]) < 1e-12 ? geo.wall_velocity_at(x) : exact.value(x); },
        {id::left_wall, id::right_wall, id::left_bottom, id::right_bottom});
    solver.set_torque_boundaries({id::right_wall, id::right_bottom},
                                 {id::left_wall, id::left_bottom});
    solver.set_viscosity(
        [](double, double, const dealii::Point<2> &, double) {
          return ViscosityValue{1.0, 0.0, 0.0};
        },
        1.0);
    solver.make_mesh();
    const auto stats = solver.solve();
    ASSERT_TRUE(stats.converged);
    // Whole cell, and away from the split (outside |x|, z < H/4) where the solution is smooth.
    errors_all.push_back(solver.l2_error(exact) / V);
    errors_away.push_back(solver.l2_error(exact,
                                          [H](const dealii::Point<2> &c)
                                          { return std::max(std::abs(c[0]), c[1]) > 0.25 * H; }) /
                          V);
    h.push_back(solver.minimal_cell_diameter());
    const auto f = solver.torques();
    std::cout << "level " << level << ": L2 error / V = " << errors_all.back()
              << ", away from the split " << errors_away.back() << ", force imbalance "
              << f.relative_imbalance() << "\n";
    // Newtonian strip: force balance of the two 'L' shapes to solver tolerance.
    EXPECT_LT(f.relative_imbalance(), 1e-8);
  }
  for (unsigned int k = 1; k < errors_all.size(); ++k)
  {
    const double order_all  = std::log2(errors_all[k - 1] / errors_all[k]);
    const double order_away = std::log2(errors_away[k - 1] / errors_away[k]);
    std::cout << "order " << k << ": whole cell " << order_all << ", away from the split "
              << order_away << "\n";
  }
  const double order_away = std::log2(errors_away[2] / errors_away[3]);
  const double order_all  = std::log2(errors_all[2] / errors_all[3]);
  // The jump at the split limits the whole-cell L2 order to 1 (the O(1) error lives in the
  // cells at the split, area ~h^2); away from it Q2 converges with its optimal order 3.
  EXPECT_GT(order_all, 0.95);
  EXPECT_GT(order_away, 2.7); // Q2: optimal 3
  EXPECT_LT(errors_away.back(), 5e-8);
}



TEST(PlanarGranular, BandSymmetricAboutTheSplitAndWidening)
{
  Case c("split_bottom_planar.prm", coarse, "planar_symmetry");
  c.parameters.linear.type         = "direct"; // symmetric to round-off, not to CG tolerance
  c.parameters.nonlinear.tolerance = 1e-11;
  const SolveReport report =
      solve_planar_split_bottom(c.parameters, c.prm, c.input, MPI_COMM_WORLD);
  ASSERT_TRUE(report.statistics.converged);
  const auto  &geo          = c.parameters.planar;
  const double H            = geo.height;
  double       worst_centre = 0.0;
  for (const auto &b : report.bands)
  {
    ASSERT_TRUE(b.fit_ok) << "z = " << b.z;
    worst_centre = std::max(worst_centre, std::abs(b.R_c) / b.W);
    EXPECT_NEAR(b.A, 0.0, 1e-9) << "z = " << b.z;
  }
  std::cout << "max |x_c| / W = " << worst_centre << "\n";
  EXPECT_LT(worst_centre, 1e-8);

  // v_y antisymmetric about x = 0 at sample points.
  auto solver = make_planar_solver(c.parameters, MPI_COMM_WORLD);
  solver->solve();
  double worst = 0.0;
  for (const double z : {0.1 * H, 0.5 * H, 0.9 * H})
    for (const double x : {0.001, 0.004, 0.011, 0.025})
    {
      const double up = dealii::VectorTools::point_value(
          solver->mapping(), solver->dof_handler(), solver->solution(), dealii::Point<2>(x, z));
      const double um = dealii::VectorTools::point_value(
          solver->mapping(), solver->dof_handler(), solver->solution(), dealii::Point<2>(-x, z));
      worst = std::max(worst, std::abs(up + um) / geo.wall_velocity);
    }
  std::cout << "max |v(x) + v(-x)| / v = " << worst << "\n";
  EXPECT_LT(worst, 1e-9);

  // The band widens upwards (Fig. 6.1): W(z) increases over the bulk of the layer.
  const double W1 = interpolate_band(report.bands, 0.25 * H).W,
               W2 = interpolate_band(report.bands, 0.5 * H).W,
               W3 = interpolate_band(report.bands, 0.75 * H).W;
  std::cout << "W(H/4) = " << W1 << " m, W(H/2) = " << W2 << " m, W(3H/4) = " << W3 << " m\n";
  EXPECT_GT(W2, 1.1 * W1);
  EXPECT_GT(W3, 1.05 * W2);
  for (std::size_t k = 1; k < report.bands.size(); ++k)
  {
    if (report.bands[k].z > 0.15 * H && report.bands[k].z < 0.9 * H)
    {
      EXPECT_GT(report.bands[k].W, report.bands[k - 1].W) << "z = " << report.bands[k].z;
    }
  }
  // Forces per unit length on the two 'L' shapes balance.
  EXPECT_LT(report.torques.relative_imbalance(), 1e-6);
  EXPECT_GT(report.torques.rotating, 0.0);
}



TEST(PlanarInput, RejectsBadPlanarEntries)
{
  try
  {
    Case c("split_bottom_planar.prm", {"Planar cell/Width=-0.01"}, "bad");
    FAIL() << "no InputError";
  }
  catch (const InputError &e)
  {
    EXPECT_NE(std::string(e.what()).find("Planar cell/Width"), std::string::npos) << e.what();
  }
  try
  {
    Case c("split_bottom_planar.prm", {"Mode=full"}, "bad");
    FAIL() << "no InputError";
  }
  catch (const InputError &e)
  {
    EXPECT_NE(std::string(e.what()).find("'Mode' = full"), std::string::npos) << e.what();
  }
}



#ifdef GRANFLOW_PLANAR_WITH_MIGRATION
TEST(PlanarMigration, SolvedFlowConservesAndStartsAtSqrtOnePointFiveW)
{
  using namespace granflow::migration;
  Case              c("split_bottom_planar.prm", coarse, "planar_migration_flow");
  const SolveReport flow = solve_planar_split_bottom(c.parameters, c.prm, c.input, MPI_COMM_WORLD);
  ASSERT_TRUE(flow.statistics.converged);

  // Eq. 6.1 in x-z on the solved band (Source = shear band file), 20 s of the Table 6.1 case.
  dealii::ParameterHandler prm;
  MigrationParameters::declare_parameters(prm);
  ParameterInput input;
  input.parameter_file = source_dir + "/parameter_files/migrate_planar.prm";
  input.overrides      = {"Shear band/Source=shear band file",
                          "Shear band/Shear band file=" + output_dir +
                              "/planar_migration_flow/shear_band.csv",
                          "Time/End time=20",
                          "Time/Time step=0.1",
                          "Output/Plot=false",
                          "Output/Write fields=false",
                          "Output/Quiet=true",
                          "Output/Directory=" + output_dir + "/planar_migration"};
  read_parameters(prm, input);
  MigrationParameters p;
  p.parse_parameters(prm);
  const MigrationReport report = run_migration(p, prm, input);
  std::cout << "max relative change of the total liquid " << report.max_conservation_error << "\n";
  EXPECT_LT(report.max_conservation_error, 1e-12);

  // The solved band itself against a stored reference (the numbers of `granflow solve
  // parameter_files/split_bottom_planar.prm --set "Mesh/Radial cells=32" --set "Mesh/Vertical
  // cells=10" --set "Mesh/Global refinements=0"`): W(H/2) = 3.2728 mm to 1 um, the wall force
  // 0.346927 N/m to 1e-5. Without it the peak check below holds for whatever band the solve
  // gives, since the profile it drives is built from that same fitted W.
  EXPECT_NEAR(
      interpolate_band(flow.bands, 0.5 * c.parameters.planar.height).W, 3.272843518099694e-3, 1e-6);
  EXPECT_NEAR(flow.torques.rotating, 0.3469272154683273, 1e-5 * 0.3469272154683273);

  // x_c(t -> 0) (Sec. 6.4): the first peak at sqrt(1.5) W in the 1D problem (Eq. 6.3) at
  // z = H/2 on that band: a check of the migration solver's t -> 0 limit on a solved profile.
  std::vector<BandSlice> rows;
  for (const auto &b : flow.bands)
    rows.push_back({b.z, b.R_c, b.W, std::abs(b.B)});
  const ShearRateProfile profile(p, rows, 0.0);
  const double           z = 0.5 * p.height, W = interpolate_band(flow.bands, z).W;
  ProblemSetup           s;
  s.dim                = 1;
  s.x_min              = p.x_min();
  s.x_max              = p.x_max();
  s.z_max              = p.height;
  s.z_fixed            = z;
  s.cells_x            = 1320;
  s.cells_z            = 1;
  s.equation           = Equation::full;
  s.liquid_diffusivity = p.liquid_diffusivity;
  s.shear_rate         = [&profile](double x, double zz) { return profile.shear_rate(x, zz); };
  s.initial            = [&p](double, double) { return p.initial_density; };
  MigrationProblem problem(s);
  problem.set_time_step(1e-3);
  problem.step();
  std::vector<double> x(6001);
  for (unsigned int k = 0; k < x.size(); ++k)
    x[k] = p.x_min() + (p.x_max() - p.x_min()) * k / (x.size() - 1.0);
  const auto front =
      liquid_front(x, problem.sample(x, z), profile.band(z).centre, p.initial_density);
  std::cout << "W(H/2) = " << W << " m; x_peak / W = " << front.right.peak / W << " right, "
            << front.left.peak / W << " left (sqrt 1.5 = " << std::sqrt(1.5) << ")\n";
  EXPECT_NEAR(front.right.peak / W / std::sqrt(1.5), 1.0, 0.02);
  EXPECT_NEAR(front.left.peak / W / std::sqrt(1.5), 1.0, 0.02);
}
#endif



int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
