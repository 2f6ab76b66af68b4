// The one-parameter weighted least squares of the NGF amplitude A (fit_cooperativity_amplitude)
// on an analytic width model, and the standard errors of the DEM erf fits that weight it.
#include "core/input_error.h"
#include "dem_calibration/calibration/nonlocal_width_fit.h"
#include "dem_calibration/calibration/shear_bands.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace granflow::calibration;

namespace
{
// W(z; A): a width that grows with the cooperativity length, sqrt(W_loc^2 + (c A d)^2), with
// W_loc(z) a local-law-like profile; monotone in A like the continuum's.
std::vector<double> model_widths(const std::vector<double> &z, const double A)
{
  std::vector<double> W;
  for (const double zi : z)
  {
    const double W_loc = 0.004 * std::pow(zi / 0.03, 0.7), cooperative = 2.5 * A * 2.2e-3;
    W.push_back(std::sqrt(W_loc * W_loc + cooperative * cooperative));
  }
  return W;
}



WidthData synthetic_data(const double A, const double sigma, const unsigned seed)
{
  WidthData                        d;
  std::mt19937                     gen(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  for (int k = 1; k <= 30; ++k)
    d.z.push_back(0.001 * k);
  d.W = model_widths(d.z, A);
  for (auto &w : d.W)
  {
    w += noise(gen);
    d.sigma.push_back(sigma);
  }
  return d;
}



WidthModel analytic_model(const WidthData &d)
{
  return [&d](const double A)
  {
    WidthEvaluation e;
    e.W        = model_widths(d.z, A);
    e.W_solver = e.W;
    return e;
  };
}
} // namespace



// Noise-free widths of A = 0.6, start at 0.3: A recovered to the tolerance, few evaluations.
TEST(NonlocalWidthFit, RecoversAmplitudeWithoutNoise)
{
  WidthData d = synthetic_data(0.6, 1e-12, 1);
  for (auto &s : d.sigma)
    s = 1e-4;
  NonlocalFitParameters p;
  p.initial_A  = 0.3;
  p.tolerance  = 1e-4;
  const auto r = fit_cooperativity_amplitude(d, analytic_model(d), p);
  EXPECT_TRUE(r.converged) << r.status;
  EXPECT_FALSE(r.at_bound);
  EXPECT_NEAR(r.A, 0.6, 0.6 * 2e-4);
  EXPECT_LT(r.chi2, 1e-3);
  EXPECT_LE(r.n_solves, 25u);
  EXPECT_EQ(r.n_solves, r.history.size());
}



// With noise sigma = 0.1 mm: the standard error matches the scatter of A over 40 data sets
// (within 30 %), and the reduced chi^2 is about 1.
TEST(NonlocalWidthFit, StandardErrorMatchesScatter)
{
  NonlocalFitParameters p;
  p.initial_A   = 0.3;
  double    sum = 0, sum2 = 0, error = 0, reduced = 0;
  const int n = 40;
  for (int k = 0; k < n; ++k)
  {
    const WidthData d = synthetic_data(0.6, 1e-4, 100 + k);
    const auto      r = fit_cooperativity_amplitude(d, analytic_model(d), p);
    ASSERT_TRUE(r.converged) << r.status;
    sum += r.A;
    sum2 += r.A * r.A;
    error += r.A_error_unscaled / n;
    reduced += r.reduced_chi2 / n;
  }
  const double mean = sum / n, spread = std::sqrt((sum2 - n * mean * mean) / (n - 1));
  EXPECT_NEAR(mean, 0.6, 3.0 * spread / std::sqrt(n));
  EXPECT_NEAR(error / spread, 1.0, 0.3);
  EXPECT_NEAR(reduced, 1.0, 0.15);
}



// A true amplitude above the bound: the fit stops at A max and says so.
TEST(NonlocalWidthFit, MinimumAtBoundIsReported)
{
  const WidthData       d = synthetic_data(2.0, 1e-12, 1);
  NonlocalFitParameters p;
  p.initial_A  = 0.5;
  p.A_max      = 1.0;
  const auto r = fit_cooperativity_amplitude(d, analytic_model(d), p);
  EXPECT_TRUE(r.at_bound);
  EXPECT_FALSE(r.converged);
  EXPECT_DOUBLE_EQ(r.A, 1.0);
  EXPECT_NE(r.status.find("A max"), std::string::npos) << r.status;
}



// The solve budget stops the fit with a message; the best point so far is kept.
TEST(NonlocalWidthFit, SolveBudgetIsHonoured)
{
  WidthData d = synthetic_data(0.6, 1e-12, 1);
  for (auto &s : d.sigma)
    s = 1e-4;
  NonlocalFitParameters p;
  p.initial_A      = 0.06;
  p.maximum_solves = 5;
  const auto r     = fit_cooperativity_amplitude(d, analytic_model(d), p);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.n_solves, 5u + 2u); // budget plus the two of the standard error
  EXPECT_NE(r.status.find("Maximum solves"), std::string::npos) << r.status;
}



// Inverted bounds and a missing continuum file are input errors naming the entry.
TEST(NonlocalWidthFit, BadParametersNameTheEntry)
{
  const auto parse = [](const std::string &assignments)
  {
    dealii::ParameterHandler prm;
    NonlocalFitParameters::declare_parameters(prm);
    prm.parse_input_from_string("subsection Nonlocal fit\n set Enabled = true\n" + assignments +
                                "end\n");
    NonlocalFitParameters p;
    p.parse_parameters(prm);
  };
  try
  {
    parse(" set Continuum parameter file = /no/such/file.prm\n");
    FAIL() << "missing file accepted";
  }
  catch (const granflow::InputError &e)
  {
    EXPECT_NE(std::string(e.what()).find("'Nonlocal fit/Continuum parameter file'"),
              std::string::npos)
        << e.what();
  }
  try
  {
    parse(" set Continuum parameter file = " GRANFLOW_TEST_DATA "/calibrate_ngf_synthetic.prm\n"
          " set A min = 1\n set A max = 0.5\n set Initial A = 0.7\n");
    FAIL() << "inverted bounds accepted";
  }
  catch (const granflow::InputError &e)
  {
    EXPECT_NE(std::string(e.what()).find("'Nonlocal fit/A max'"), std::string::npos) << e.what();
  }
}



// Standard error of W of the DEM erf fit: against the scatter of W over noisy profiles.
TEST(ShearBands, WidthStandardErrorMatchesScatter)
{
  const double W = 0.008, R_c = 0.08, sigma = 0.01;
  double       sum = 0, sum2 = 0, error = 0;
  const int    n = 60;
  for (int k = 0; k < n; ++k)
  {
    std::mt19937                     gen(k);
    std::normal_distribution<double> noise(0.0, sigma);
    CGTable                          t;
    for (const char *c : {"r", "z", "omega", "phi", "gdot", "p", "I"})
      t.columns[c];
    for (int i = 0; i < 47; ++i)
    {
      const double r = 0.03 + 0.08 * i / 46.0;
      t.columns["r"].push_back(r);
      t.columns["z"].push_back(0.01);
      t.columns["omega"].push_back(0.5 + 0.5 * std::erf((r - R_c) / W) + noise(gen));
      t.columns["phi"].push_back(0.6);
      t.columns["gdot"].push_back(1.0);
      t.columns["p"].push_back(100.0);
      t.columns["I"].push_back(1e-3);
      ++t.rows;
    }
    const auto rows = extract_dem_shear_bands(t, 0.03, 0.11, 0.3);
    ASSERT_EQ(rows.size(), 1u);
    sum += rows[0].W;
    sum2 += rows[0].W * rows[0].W;
    error += rows[0].W_error / n;
    EXPECT_GT(rows[0].R_c_error, 0.0);
  }
  const double mean = sum / n, spread = std::sqrt((sum2 - n * mean * mean) / (n - 1));
  EXPECT_NEAR(mean, W, 3.0 * spread / std::sqrt(n));
  EXPECT_NEAR(error / spread, 1.0, 0.3);
}
