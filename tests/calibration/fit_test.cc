// Fits: each factor of the generalized rheology, the full law, Mohr-Coulomb and the shear-band
// profiles recover known coefficients from synthetic data.
#include "dem_calibration/calibration/calibration_run.h"
#include "dem_calibration/calibration/rheology_fits.h"
#include "dem_calibration/calibration/shear_bands.h"
#include "rheology/friction_law.h"
#include "rheology/rheology_parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace granflow;
using namespace granflow::calibration;

namespace
{
// Known coefficients, deliberately different from the thesis defaults (the start values).
rheology::FrictionCoefficients truth()
{
  rheology::FrictionCoefficients c;
  c.mu_o      = 0.18;
  c.mu_inf    = 0.45;
  c.I_o       = 0.05;
  c.I_star    = 8e-5;
  c.alpha1    = 0.55;
  c.p_o_star  = 0.5;
  c.beta      = 0.5;
  c.a_prime   = 0.6;
  c.p_go_star = 1.5;
  c.a         = 1.2;
  return c;
}



double log_uniform(std::mt19937 &g, double a, double b)
{
  return std::exp(std::uniform_real_distribution<double>(std::log(a), std::log(b))(g));
}



// n points of the full law with relative noise; the state covers the band-centre ranges.
std::vector<StatePoint> synthetic(int                             n,
                                  double                          noise,
                                  unsigned                        seed,
                                  double                          I_lo,
                                  double                          I_hi,
                                  bool                            wet,
                                  const rheology::FactorSwitches &on = {})
{
  std::mt19937                        gen(seed);
  std::normal_distribution<double>    eps(0.0, noise);
  const rheology::GeneralizedFriction law(truth(), on);
  std::vector<StatePoint>             v;
  for (int k = 0; k < n; ++k)
  {
    StatePoint q;
    q.I          = log_uniform(gen, I_lo, I_hi);
    q.p_star     = log_uniform(gen, 2e-4, 0.02);
    q.pg_star    = log_uniform(gen, 0.2, 60.0);
    q.Bo         = wet ? log_uniform(gen, 0.01, 2.0) : 0.0;
    q.mu         = law.evaluate({q.I, q.p_star, q.pg_star, q.Bo}).mu * (1.0 + eps(gen));
    q.gdot_ratio = 0.9;
    q.wet        = wet;
    v.push_back(q);
  }
  return v;
}



void expect_within_two_errors(const FitReport &f, const std::string &name, double expected)
{
  const auto &p = f[name];
  ASSERT_TRUE(p.determined) << f.name << ": " << name << ": " << p.note;
  EXPECT_LT(std::abs(p.value - expected), 2.0 * p.error)
      << f.name << ": " << name << " = " << p.value << " +- " << p.error << ", true " << expected;
  std::cout << f.name << ": " << name << " = " << p.value << " +- " << p.error << " (true "
            << expected << ", " << f.n_points << " points, R^2 " << f.r_squared << ")\n";
}
} // namespace



// mu_o, p_o* and beta are strongly correlated, so check the coverage of the 2-sigma intervals
// over 20 noise realisations (expected 95%) rather than one draw; every draw within 4 sigma.
TEST(Fits, SoftnessRecovered)
{
  const auto t      = truth();
  int        inside = 0, draws = 20;
  for (int seed = 0; seed < draws; ++seed)
  {
    std::mt19937                     gen(100 + seed);
    std::normal_distribution<double> eps(0.0, 0.01);
    std::vector<StatePoint>          pts(200);
    for (auto &q : pts)
    {
      q.p_star = log_uniform(gen, 1e-3, 0.3);
      q.mu     = t.mu_o * (1.0 - std::pow(q.p_star / t.p_o_star, t.beta)) * (1.0 + eps(gen));
    }
    const FitReport f  = fit_softness(pts, {}, /*fit_beta=*/true, {});
    bool            ok = true;
    for (const auto &[name, value] : {std::pair<std::string, double>{"mu_o", t.mu_o},
                                      {"p_o_star", t.p_o_star},
                                      {"beta", t.beta}})
    {
      ASSERT_TRUE(f[name].determined) << name;
      const double z = std::abs(f[name].value - value) / f[name].error;
      EXPECT_LT(z, 4.0) << name << " seed " << seed;
      ok = ok && z < 2.0;
    }
    inside += ok;
  }
  // All three inside 2 sigma in at least 80% of the draws (~86% expected for 3 correlated).
  EXPECT_GE(inside, 16) << inside << " of " << draws;
  std::cout << "softness f_p: all three coefficients within 2 standard errors in " << inside
            << " of " << draws << " noise draws\n";
}



TEST(Fits, MuIRecovered)
{
  rheology::FactorSwitches on;
  on.creep = on.softness = on.surface = on.cohesion = false;
  const auto pts                                    = synthetic(200, 0.01, 2, 1e-3, 0.5, false, on);
  // f_p is applied by the fit: make it 1 by a huge p_o*.
  rheology::FrictionCoefficients c;
  c.p_o_star        = 1e300;
  const FitReport f = fit_mu_I(pts, c, {});
  expect_within_two_errors(f, "mu_o", truth().mu_o);
  expect_within_two_errors(f, "mu_inf", truth().mu_inf);
  expect_within_two_errors(f, "I_o", truth().I_o);
}



TEST(Fits, SurfaceCreepCohesionRecovered)
{
  rheology::FrictionCoefficients known = truth();
  {
    rheology::FactorSwitches on;
    on.creep = on.cohesion = false;
    const FitReport f      = fit_surface(synthetic(200, 0.01, 3, 1e-3, 0.1, false, on), known, {});
    expect_within_two_errors(f, "a_prime", known.a_prime);
    expect_within_two_errors(f, "p_go_star", known.p_go_star);
  }
  {
    rheology::FactorSwitches on;
    on.cohesion       = false;
    const FitReport f = fit_creep(synthetic(300, 0.01, 4, 1e-6, 1e-2, false, on), known, {});
    expect_within_two_errors(f, "I_star", known.I_star);
    expect_within_two_errors(f, "alpha1", known.alpha1);
  }
  {
    rheology::FactorSwitches on;
    on.creep          = false;
    const FitReport f = fit_cohesion(synthetic(200, 0.01, 5, 1e-3, 0.1, true, on), known, {});
    expect_within_two_errors(f, "mu_o_wet", known.mu_o);
    expect_within_two_errors(f, "a", known.a);
  }
}



// The full generalized law: all nine dry coefficients at once (Eq. 2.22).
TEST(Fits, FullGeneralizedLawRecovered)
{
  auto pts = synthetic(1500, 0.005, 6, 1e-6, 0.5, false);
  // Add high-softness points so p_o* and beta are constrained.
  std::mt19937                        gen(16);
  std::normal_distribution<double>    eps(0.0, 0.005);
  const rheology::GeneralizedFriction law(truth(), {});
  for (int k = 0; k < 300; ++k)
  {
    StatePoint q;
    q.I       = log_uniform(gen, 1e-3, 0.1);
    q.p_star  = log_uniform(gen, 0.01, 0.3);
    q.pg_star = log_uniform(gen, 5.0, 60.0);
    q.mu      = law.evaluate({q.I, q.p_star, q.pg_star, 0.0}).mu * (1.0 + eps(gen));
    pts.push_back(q);
  }
  std::map<std::string, bool> free;
  for (const auto *n :
       {"mu_o", "mu_inf", "I_o", "I_star", "alpha1", "p_o_star", "beta", "a_prime", "p_go_star"})
    free[n] = true;
  const FitReport f = fit_generalized(pts, {}, free, {});
  ASSERT_EQ(f.status.rfind("ok", 0), 0u) << f.status;
  const auto t = truth();
  expect_within_two_errors(f, "mu_o", t.mu_o);
  expect_within_two_errors(f, "mu_inf", t.mu_inf);
  expect_within_two_errors(f, "I_o", t.I_o);
  expect_within_two_errors(f, "I_star", t.I_star);
  expect_within_two_errors(f, "alpha1", t.alpha1);
  expect_within_two_errors(f, "p_o_star", t.p_o_star);
  expect_within_two_errors(f, "beta", t.beta);
  expect_within_two_errors(f, "a_prime", t.a_prime);
  expect_within_two_errors(f, "p_go_star", t.p_go_star);
}



// Too few points or a degenerate data set: reported as not determined, thesis value kept.
TEST(Fits, UndeterminedCoefficientsKeepTheDefault)
{
  std::vector<StatePoint> pts(3);
  for (int k = 0; k < 3; ++k)
    pts[k].I = 0.01, pts[k].p_star = 0.002, pts[k].pg_star = 10, pts[k].mu = 0.2;
  // 3 points for 3 coefficients: I_o and mu_inf are held at the thesis values, mu_o alone
  // is fitted.
  const FitReport f = fit_mu_I(pts, {}, {});
  EXPECT_FALSE(f["I_o"].determined);
  EXPECT_FALSE(f["mu_inf"].determined);
  EXPECT_FALSE(f["I_o"].note.empty());
  EXPECT_EQ(f["mu_inf"].value, 0.40);
  EXPECT_EQ(f["I_o"].value, 0.07);
  EXPECT_TRUE(std::isfinite(f["mu_o"].value));
  EXPECT_TRUE(std::isnan(f["I_o"].error));
  const FitReport none = fit_mu_I({}, {}, {});
  for (const auto &p : none.parameters)
    EXPECT_FALSE(p.determined) << p.name;
  // All at one I: mu_o, mu_inf, I_o are not separable although there are enough points.
  std::vector<StatePoint> same(20, pts[0]);
  for (int k = 0; k < 20; ++k)
    same[k].mu = 0.2 + 1e-3 * ((k % 3) - 1);
  const FitReport g            = fit_mu_I(same, {}, {});
  int             undetermined = 0;
  for (const auto &p : g.parameters)
  {
    EXPECT_TRUE(std::isfinite(p.value)) << p.name;
    undetermined += !p.determined;
  }
  EXPECT_GE(undetermined, 2);
}



TEST(Fits, MohrCoulombRecovered)
{
  std::mt19937                     gen(8);
  std::normal_distribution<double> eps(0.0, 2.0);
  std::vector<StatePoint>          pts;
  for (int k = 0; k < 100; ++k)
  {
    StatePoint q;
    q.p   = 100.0 + 5.0 * k;
    q.tau = 0.15 * q.p + 25.0 + eps(gen);
    pts.push_back(q);
  }
  const FitReport f = fit_mohr_coulomb(pts, {});
  expect_within_two_errors(f, "mu", 0.15);
  expect_within_two_errors(f, "c", 25.0);
}



namespace
{
// A synthetic coarse-grained table with omega = 1/2 + 1/2 erf((r - R_c(z))/W(z)).
CGTable band_table(double H, double W_top, double beta)
{
  CGTable t;
  for (const auto *n : {"r", "z", "omega", "phi", "gdot", "p", "I"})
    t.columns[n];
  for (int kz = 1; kz <= 20; ++kz)
    for (int kr = 0; kr < 47; ++kr)
    {
      const double z = H * kz / 20.0, r = 0.03 + 0.07 * kr / 46.0;
      const double s  = 1 - z / H;
      const double W  = W_top * std::pow(1 - s * s, beta);
      const double Rc = 0.085 - 0.3 * z;
      t.columns["r"].push_back(r);
      t.columns["z"].push_back(z);
      t.columns["omega"].push_back(0.5 + 0.5 * std::erf((r - Rc) / W));
      t.columns["phi"].push_back(0.6);
      t.columns["gdot"].push_back(std::exp(-std::pow((r - Rc) / W, 2)));
      t.columns["p"].push_back(1000 * (H - z));
      t.columns["I"].push_back(1e-3);
      ++t.rows;
    }
  return t;
}
} // namespace



// Noise-free erf profiles: R_c and W recovered exactly; W(z) gives W_top and beta.
TEST(ShearBands, ErfFitAndWidthProfileRecovered)
{
  const double H = 0.04, W_top = 0.012, beta = 0.6;
  const auto   rows = extract_dem_shear_bands(band_table(H, W_top, beta), 0.03, 0.10, 0.3);
  ASSERT_EQ(rows.size(), 20u);
  for (const auto &b : rows)
  {
    const double s = 1 - b.z / H;
    EXPECT_NEAR(b.R_c, 0.085 - 0.3 * b.z, 1e-9);
    EXPECT_NEAR(b.W, W_top * std::pow(1 - s * s, beta), 1e-9);
    EXPECT_NEAR(b.A, 0.5, 1e-8);
    EXPECT_NEAR(b.B, 0.5, 1e-8);
    EXPECT_LT(b.fit_rms, 1e-9);
  }
  const FitReport w = fit_width_profile(rows, H, 0.0, H);
  EXPECT_NEAR(w["W_top"].value, W_top, 1e-9);
  EXPECT_NEAR(w["beta"].value, beta, 1e-7);
  const std::string csv = dem_shear_band_csv(rows);
  EXPECT_EQ(csv.substr(0, 9), "# units: ");
  EXPECT_NE(csv.find("\nz,R_c,W,A,B,gdot_max,p,I_centre,fit_rms,R_c_error,W_error,reason\n"),
            std::string::npos);
}



// The band-fit sanity rule on the DEM side: with the fit range cut to r in [0.03, 0.05], the
// bands (R_c = 0.085 - 0.3 z >= 0.073 m) lie outside it at every height: no band, each with
// its reason, none in the result.
TEST(DemShearBands, BandOutsideTheRangeIsNoBand)
{
  std::vector<DemBandRow> none;
  const auto rows = extract_dem_shear_bands(band_table(0.04, 0.012, 0.6), 0.03, 0.05, 0.3, &none);
  EXPECT_TRUE(rows.empty());
  ASSERT_EQ(none.size(), 20u);
  for (const auto &b : none)
  {
    EXPECT_FALSE(b.reason.empty()) << "z = " << b.z;
    EXPECT_TRUE(std::isnan(b.R_c) && std::isnan(b.W)) << "z = " << b.z;
  }
  const std::string csv = dem_shear_band_csv(none);
  EXPECT_NE(csv.find(",nan,nan,"), std::string::npos);
}



// The calibrated block parses through RheologyParameters unchanged.
TEST(CalibratedBlock, ParsesAsRheologySection)
{
  CalibrationResult r;
  r.coefficients = truth();
  for (const auto *n : {"mu_o",
                        "mu_inf",
                        "I_o",
                        "I_star",
                        "alpha1",
                        "p_o_star",
                        "beta",
                        "a_prime",
                        "p_go_star",
                        "a"})
  {
    CoefficientResult c;
    c.name = n;
    r.table.push_back(c);
  }
  const auto t     = truth();
  r.table[0].value = t.mu_o, r.table[0].determined = true, r.table[0].error = 0.01;
  r.table[1].value = t.mu_inf, r.table[2].value = t.I_o, r.table[3].value = t.I_star;
  r.table[4].value = t.alpha1, r.table[5].value = t.p_o_star, r.table[6].value = t.beta;
  r.table[7].value = t.a_prime, r.table[8].value = t.p_go_star, r.table[9].value = t.a;
  r.mean_volume_fraction = 0.58;
  rheology::Material m;
  m.surface_tension      = 0.02;
  const std::string text = calibrated_rheology_prm(r, m);

  dealii::ParameterHandler prm;
  rheology::RheologyParameters::declare_parameters(prm);
  prm.parse_input_from_string(text);
  rheology::RheologyParameters p;
  p.parse_parameters(prm);
  EXPECT_EQ(p.model, "generalized");
  EXPECT_DOUBLE_EQ(p.friction.mu_o, t.mu_o);
  EXPECT_DOUBLE_EQ(p.friction.I_star, t.I_star);
  EXPECT_DOUBLE_EQ(p.friction.a_prime, t.a_prime);
  EXPECT_DOUBLE_EQ(p.constant_volume_fraction, 0.58);
  EXPECT_DOUBLE_EQ(p.material.surface_tension, 0.02);
  EXPECT_NEAR(p.material.contact_angle, m.contact_angle, 1e-12);
}
