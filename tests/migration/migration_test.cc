// Liquid migration (Ch. 6): conservation, plain diffusion against the spreading Gaussian with its
// convergence order, x_c(t -> 0) = sqrt(1.5) W (Sec. 6.4), drift only against Eq. 6.13, the
// drift + diffusion split of Eq. 6.5, Eq. 6.2 on synthetic profiles, band tables.
#include "solver/migration/analytic.h"
#include "solver/migration/liquid_front.h"
#include "solver/migration/migration_parameters.h"
#include "solver/migration/migration_problem.h"
#include "solver/migration/shear_rate_profile.h"

#include "core/input_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

using namespace granflow::migration;

namespace
{
// Table 6.1 planar cell with the prescribed band (the defaults are Table 6.1).
MigrationParameters table_6_1()
{
  MigrationParameters p;
  p.geometry = Geometry::planar;
  p.source   = ShearRateSource::prescribed;
  return p;
}



ProblemSetup planar_setup(const MigrationParameters &p,
                          const ShearRateProfile    &profile,
                          const unsigned int         dim,
                          const double               z,
                          const unsigned int         cells_x,
                          const unsigned int         cells_z,
                          const Equation             equation)
{
  ProblemSetup s;
  s.dim                = dim;
  s.x_min              = p.x_min();
  s.x_max              = p.x_max();
  s.z_max              = p.height;
  s.z_fixed            = z;
  s.cells_x            = cells_x;
  s.cells_z            = cells_z;
  s.equation           = equation;
  s.liquid_diffusivity = p.liquid_diffusivity;
  s.shear_rate         = [&profile](double x, double zz) { return profile.shear_rate(x, zz); };
  const double Q_0     = p.initial_density;
  s.initial            = [Q_0](double, double) { return Q_0; };
  return s;
}



std::vector<double> linspace(const double a, const double b, const unsigned int n)
{
  std::vector<double> x(n);
  for (unsigned int k = 0; k < n; ++k)
    x[k] = a + (b - a) * k / (n - 1.0);
  return x;
}

// Step @p problem to time T with dt ~ h^2 (the diffusion-limited step of the convergence
// studies: the time error then falls like the spatial one).
void run_to(MigrationProblem &problem, const double T, const double h)
{
  const unsigned steps = static_cast<unsigned>(std::lround(T / (h * h)));
  problem.set_time_step(T / steps);
  for (unsigned k = 0; k < steps; ++k)
    problem.step();
}
} // namespace



TEST(MigrationConservation, PlanarRingAndAllEquationsToOneE12)
{
  auto p = table_6_1();
  for (const Geometry geometry : {Geometry::planar, Geometry::ring})
    for (const Equation equation : {Equation::full, Equation::drift, Equation::diffusion})
    {
      p.geometry = geometry;
      if (geometry == Geometry::ring)
        p.height = 0.04, p.top_width = 0.01, p.top_centre = 0.072;
      const ShearRateProfile profile(p);
      // Drift and diffusion alone are the 1D forms of Eq. 6.5.
      const unsigned int dim = equation == Equation::full ? 2 : 1;
      ProblemSetup       s   = planar_setup(p, profile, dim, 0.5 * p.height, 60, 16, equation);
      s.axisymmetric         = geometry == Geometry::ring;
      // A non-uniform start, so that the check is not trivially satisfied by Q = const.
      s.initial = [](double x, double z) { return 0.01 + 0.005 * std::sin(300 * x + 100 * z); };
      MigrationProblem problem(s);
      problem.set_time_step(0.5);
      const double total0 = problem.total_liquid();
      double       worst  = 0.0;
      for (int k = 0; k < 200; ++k)
      {
        problem.step();
        worst = std::max(worst, std::abs(problem.total_liquid() / total0 - 1.0));
      }
      std::cout << "conservation " << to_string(geometry) << " " << to_string(equation) << ": "
                << worst << " after 200 steps\n";
      EXPECT_LT(worst, 1e-12);
    }
}



// Constant gdot: Eq. 6.1 is dQ/dt = D lap Q, D = D_liq gdot; the Gaussian pulse spreads as
// sigma^2 = sigma_0^2 + 2 D t. dt ~ h^2 so that the implicit Euler error falls as h^2 too.
TEST(MigrationDiffusion, SpreadingGaussian1DSecondOrder)
{
  const double        D = 1.0, sigma0 = 0.05, A = 1.0, Q_0 = 0.5, T = 0.01;
  std::vector<double> errors;
  for (const unsigned int n : {100u, 200u, 400u})
  {
    ProblemSetup s;
    s.dim                = 1;
    s.x_min              = -1.0;
    s.x_max              = 1.0;
    s.cells_x            = n;
    s.liquid_diffusivity = 0.5;
    s.shear_rate         = [](double, double) { return 2.0; };
    s.initial            = [&](double x, double)
    { return Q_0 + A * std::exp(-x * x / (2 * sigma0 * sigma0)); };
    MigrationProblem problem(s);
    run_to(problem, T, 2.0 / n);
    errors.push_back(
        problem.l2_error([&](double x, double)
                         { return analytic::spreading_gaussian(x * x, T, D, sigma0, A, Q_0, 1); }));
  }
  const double order1 = std::log2(errors[0] / errors[1]), order2 = std::log2(errors[1] / errors[2]);
  std::cout << "1D diffusion L2 errors " << errors[0] << " " << errors[1] << " " << errors[2]
            << ", orders " << order1 << " " << order2 << "\n";
  EXPECT_LT(errors[2], 2e-4);
  EXPECT_GT(order2, 1.9);
  EXPECT_LT(order2, 2.1);
}



TEST(MigrationDiffusion, SpreadingGaussian2DSecondOrder)
{
  const double        D = 1.0, sigma0 = 0.1, A = 1.0, Q_0 = 0.5, T = 0.01;
  std::vector<double> errors;
  for (const unsigned int n : {40u, 80u})
  {
    ProblemSetup s;
    s.dim   = 2;
    s.x_min = -1.0, s.x_max = 1.0, s.z_min = -1.0, s.z_max = 1.0;
    s.cells_x = n, s.cells_z = n;
    s.liquid_diffusivity = 1.0;
    s.shear_rate         = [](double, double) { return 1.0; };
    s.initial            = [&](double x, double z)
    { return Q_0 + A * std::exp(-(x * x + z * z) / (2 * sigma0 * sigma0)); };
    MigrationProblem problem(s);
    run_to(problem, T, 2.0 / n);
    errors.push_back(problem.l2_error(
        [&](double x, double z)
        { return analytic::spreading_gaussian(x * x + z * z, T, D, sigma0, A, Q_0, 2); }));
  }
  const double order = std::log2(errors[0] / errors[1]);
  std::cout << "2D diffusion L2 errors " << errors[0] << " " << errors[1] << ", order " << order
            << "\n";
  EXPECT_GT(order, 1.8);
  EXPECT_LT(errors[1], 2e-3);
}



// Sec. 6.4: after the first short step the liquid collects where d^2 gdot/dx^2 is largest,
// x = sqrt(1.5) W; Eq. 6.2's centroid of the same lobe is sqrt(2) W.
TEST(MigrationFront, InitialPeakIsSqrtOnePointFiveW)
{
  const auto             p = table_6_1();
  const ShearRateProfile profile(p);
  const double           z = 0.008, W = profile.band(z).width;
  MigrationProblem       problem(planar_setup(p, profile, 1, z, 1320, 1, Equation::full));
  problem.set_time_step(1e-3);
  problem.step();
  const auto   x          = linspace(p.x_min(), p.x_max(), 6001);
  const auto   front      = liquid_front(x, problem.sample(x, z), 0.0, p.initial_density);
  const double ratio_peak = front.right.peak / W, ratio_centroid = front.right.centroid / W;
  std::cout << "t -> 0 (Eq. 6.3): x_peak/W = " << ratio_peak << " (sqrt 1.5 = " << std::sqrt(1.5)
            << "), left " << front.left.peak / W << "; x_c/W = " << ratio_centroid
            << " (sqrt 2 = " << std::sqrt(2.0) << ")\n";
  EXPECT_NEAR(ratio_peak / std::sqrt(1.5), 1.0, 0.02);
  EXPECT_NEAR(front.left.peak / W / std::sqrt(1.5), 1.0, 0.02);
  EXPECT_NEAR(ratio_centroid / std::sqrt(2.0), 1.0, 0.02);

  // The same in the x-z field (Eq. 6.1): dQ/dt(0) = D_liq Q_0 lap(gdot), and d^2 gdot/dz^2 (W
  // grows with z) moves the first peak outwards, to the maximum of lap(gdot) along x.
  MigrationProblem field(planar_setup(p, profile, 2, 0.0, 264, 64, Equation::full));
  field.set_time_step(1e-3);
  field.step();
  const auto   front2 = liquid_front(x, field.sample(x, z), 0.0, p.initial_density);
  double       x_lap = 0.0, lap_max = -1e300;
  const double h = 1e-5;
  for (const double xi : linspace(0.0, 0.03, 30001))
  {
    const auto   g = [&](double a, double b) { return profile.shear_rate(a, b); };
    const double lap =
        (g(xi + h, z) + g(xi - h, z) + g(xi, z + h) + g(xi, z - h) - 4 * g(xi, z)) / (h * h);
    if (lap > lap_max)
      lap_max = lap, x_lap = xi;
  }
  std::cout << "t -> 0 (Eq. 6.1, x-z): x_peak/W = " << front2.right.peak / W
            << " (max of lap gdot: " << x_lap / W << "), x_c/W = " << front2.right.centroid / W
            << "\n";
  EXPECT_NEAR(front2.right.peak / x_lap, 1.0, 0.03);
}



TEST(MigrationDrift, AnalyticHelpers)
{
  for (const double u : {1e-3, 0.1, 1.0, 5.0, 20.0, 100.0})
    EXPECT_NEAR(
        analytic::inverse_exponential_integral(analytic::exponential_integral(u)) / u, 1.0, 1e-12);
  // The characteristic foot against a direct RK4 integration of dx/dt = -C x e^{-x^2/W^2}/W^3
  // backwards in time.
  const double W = 0.007, C = 2e-5 * 0.00534 / std::sqrt(M_PI), t = 20.0;
  for (const double x : {0.001, 0.005, 0.01, 0.02, 0.04})
  {
    double       y = x;
    const int    n = 20000;
    const double h = t / n;
    auto         f = [&](double s) { return -C * s * std::exp(-s * s / (W * W)) / (W * W * W); };
    for (int k = 0; k < n; ++k)
    {
      const double k1 = f(y), k2 = f(y + 0.5 * h * k1), k3 = f(y + 0.5 * h * k2),
                   k4 = f(y + h * k3);
      y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    EXPECT_NEAR(analytic::drift_characteristic_foot(x, t, W, C) / y, 1.0, 1e-9) << "x = " << x;
  }
}



// Sec. 6.5.1: the drift-only numerical solution (Eq. 6.8 written as dQ/dt = div(Q grad(D)/2))
// against the analytic Eq. 6.13, defined for x != 0 on the infinite line (the walls at 15 d are
// 4 W away and see no drift).
TEST(MigrationDrift, NumericalAgainstEquation6_13)
{
  const auto             p = table_6_1();
  const ShearRateProfile profile(p);
  // At t = 10 s the centre has drained to Q_a(0) = 0.19 Q_0 and the peak has formed; later the
  // peak steepens (the characteristics converge beyond W/sqrt(2)) and needs finer meshes.
  const double        z = 0.008, W = profile.band(z).width, T = 10.0;
  std::vector<double> errors;
  for (const unsigned int n : {132u, 264u, 528u})
  {
    MigrationProblem problem(planar_setup(p, profile, 1, z, n, 1, Equation::drift));
    // dt ~ h^2: implicit Euler's first-order error falls with the spatial one.
    const unsigned steps = 100 * (n / 132) * (n / 132);
    problem.set_time_step(T / steps);
    for (unsigned k = 0; k < steps; ++k)
      problem.step();
    double     worst = 0.0;
    const auto pts   = problem.support_points();
    const auto Q     = problem.nodal_values();
    for (std::size_t i = 0; i < pts.size(); ++i)
    {
      const double Qa = analytic::drift_only_density(
          pts[i].first, T, W, p.velocity_jump, p.liquid_diffusivity, p.initial_density);
      worst = std::max(worst, std::abs(Q[i] - Qa) / p.initial_density);
    }
    errors.push_back(worst);
  }
  const double Qc = analytic::drift_only_density(
      0.0, T, W, p.velocity_jump, p.liquid_diffusivity, p.initial_density);
  const double order = std::log2(errors[1] / errors[2]);
  std::cout << "drift only vs Eq. 6.13 at t = " << T << " s: max |Q - Q_a|/Q_0 = " << errors[0]
            << ", " << errors[1] << ", " << errors[2] << " (order " << order
            << "); Q_a(0)/Q_0 = " << Qc / p.initial_density << "\n";
  EXPECT_LT(errors[2], 2e-3);
  EXPECT_GT(order, 1.8);
}



// Sec. 6.5.4: for a short time the increments of the drift-only and diffusion-only runs add up to
// the increment of the full equation.
TEST(MigrationDrift, DriftPlusDiffusionIsFullForShortTimes)
{
  const auto                       p = table_6_1();
  const ShearRateProfile           profile(p);
  const double                     z = 0.008;
  std::vector<std::vector<double>> dQ;
  for (const Equation e : {Equation::full, Equation::drift, Equation::diffusion})
  {
    MigrationProblem problem(planar_setup(p, profile, 1, z, 528, 1, e));
    problem.set_time_step(0.01);
    problem.step();
    auto Q = problem.nodal_values();
    for (auto &q : Q)
      q -= p.initial_density;
    dQ.push_back(Q);
  }
  double worst = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < dQ[0].size(); ++i)
  {
    worst = std::max(worst, std::abs(dQ[1][i] + dQ[2][i] - dQ[0][i]));
    scale = std::max(scale, std::abs(dQ[0][i]));
  }
  std::cout << "drift + diffusion - full after one step: " << worst / scale << " of max |dQ|\n";
  EXPECT_LT(worst / scale, 0.02);
}



TEST(MigrationFront, Equation6_2OnSyntheticProfile)
{
  // Q - Q_0 = a box on 2 < |x - 1| < 4 (left) and a triangle peaking at x - 1 = 3 (right).
  const double        c = 1.0, Q_0 = 1.0;
  const auto          x = linspace(-10.0, 10.0, 20001);
  std::vector<double> Q(x.size(), Q_0 - 0.5);
  for (std::size_t k = 0; k < x.size(); ++k)
  {
    const double s = x[k] - c;
    if (s < -2 && s > -4)
      Q[k] = Q_0 + 1.0;
    if (s > 2 && s < 4)
      Q[k] = Q_0 + 1.0 - std::abs(s - 3);
  }
  const auto row = liquid_front(x, Q, c, Q_0);
  EXPECT_NEAR(row.left.centroid, 3.0, 1e-3);
  EXPECT_NEAR(row.right.centroid, 3.0, 1e-3);
  EXPECT_NEAR(row.right.peak, 3.0, 1e-3);
  EXPECT_DOUBLE_EQ(row.Q_max, Q_0 + 1.0);
  EXPECT_DOUBLE_EQ(row.Q_min, Q_0 - 0.5);
  // Nothing above Q_0: no front.
  const auto none = liquid_front(x, std::vector<double>(x.size(), Q_0), c, Q_0);
  EXPECT_TRUE(std::isnan(none.right.centroid));
  EXPECT_TRUE(std::isnan(none.left.peak));
}



TEST(MigrationShearRate, PrescribedAndTabulatedBands)
{
  auto                   p = table_6_1();
  const ShearRateProfile planar(p);
  // Eq. 2.34 at z = H is W_top; gdot_max = v/(W sqrt(pi)); integral over x is v.
  EXPECT_NEAR(planar.band(p.height).width, p.top_width, 1e-15);
  EXPECT_NEAR(
      planar.shear_rate(0.0, p.height), p.velocity_jump / (p.top_width * std::sqrt(M_PI)), 1e-12);
  double integral = 0.0;
  for (const double x : linspace(p.x_min(), p.x_max(), 20001))
    integral += planar.shear_rate(x, 0.01) * p.width / 20000;
  EXPECT_NEAR(integral / p.velocity_jump, 1.0, 1e-6);
  EXPECT_NEAR(planar.band(0.0).width, p.minimum_width, 1e-15);

  p.geometry      = Geometry::ring;
  p.height        = 0.04;
  const auto rows = read_band_slices(GRANFLOW_MIGRATION_TEST_DATA "/ring_dry_shear_band.csv");
  ASSERT_GT(rows.size(), 10u);
  const ShearRateProfile ring(p, rows, 0.01);
  const BandSlice        b = ring.band(rows[5].z);
  EXPECT_NEAR(b.centre, rows[5].centre, 1e-15);
  // The Gaussian peaks at R_c with 2 pi f r 2B/(W sqrt(pi)) (B = 0.5 when the file has no B).
  EXPECT_NEAR(ring.shear_rate(b.centre, b.z),
              2 * M_PI * 0.01 * b.centre / (b.width * std::sqrt(M_PI)),
              1e-12);
  EXPECT_GT(ring.shear_rate(b.centre, b.z), ring.shear_rate(b.centre + 0.5 * b.width, b.z));
}



TEST(MigrationParameters, RangeChecksNameTheEntry)
{
  auto p               = table_6_1();
  p.liquid_diffusivity = 0.0;
  try
  {
    p.validate();
    FAIL() << "no error";
  }
  catch (const granflow::InputError &e)
  {
    EXPECT_NE(std::string(e.what()).find("Migration/Liquid diffusivity"), std::string::npos);
  }
  p           = table_6_1();
  p.time_step = -1;
  EXPECT_THROW(p.validate(), granflow::InputError);
  p               = table_6_1();
  p.front_heights = {0.5};
  EXPECT_THROW(p.validate(), granflow::InputError);
}
