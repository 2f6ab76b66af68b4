// Calibration ensemble: seed spread of every coefficient over replica sets, the flag for a
// spread beyond 3 fit errors, and the creep rate law I* ~ Omega^n, on synthetic critical-state
// data of three rotation rates x three replicas drawn from the generalized law (Eq. 2.22).
#include "dem_calibration/calibration/ensemble.h"
#include "dem_calibration/calibration/rheology_fits.h"
#include "rheology/friction_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <tuple>

using namespace granflow;
using namespace granflow::calibration;

namespace
{
// The rates [rev/s] and their creep numbers: I*(f) = I*_1 (f / f_1)^n_true.
const double rates[3] = {0.05, 0.2, 0.8};
const double I_star_1 = 2e-5;

double log_uniform(std::mt19937 &g, double a, double b)
{
  return std::exp(std::uniform_real_distribution<double>(std::log(a), std::log(b))(g));
}



// One run at rate index k: the inertial numbers scale with the rate (I ~ f as in the cell),
// band centre (gdot_ratio 0.9) I in s [1e-3, 0.03], tails (0.3) I in I*(f) [0.1, 100], with
// s = f / f_1; 1% noise on mu.
EnsembleRun synthetic_run(int k, int replica, double creep_exponent, double mu_o_shift = 0)
{
  rheology::FrictionCoefficients c; // thesis values except I*
  c.mu_o += mu_o_shift;
  const double s = rates[k] / rates[0];
  c.I_star       = I_star_1 * std::pow(s, creep_exponent);
  const rheology::GeneralizedFriction law(c, {});
  std::mt19937                        gen(1000 * (k + 1) + 17 * replica + 5);
  std::normal_distribution<double>    eps(0.0, 0.01);
  EnsembleRun                         run;
  run.name                         = "rate" + std::to_string(k) + "_seed" + std::to_string(replica);
  run.condition.rotation_frequency = rates[k];
  run.condition.fill_height        = 0.04;
  run.condition.gravity            = 9.81;
  run.condition.surface_tension    = 0.0;
  run.dem_seed                     = 11 + replica;
  for (int i = 0; i < 400; ++i)
  {
    StatePoint q;
    const bool centre = i < 250;
    q.I               = centre ? log_uniform(gen, 1e-3 * s, 0.03 * s)
                               : log_uniform(gen, 0.1 * c.I_star, 100 * c.I_star);
    q.p_star          = log_uniform(gen, 2e-4, 0.02);
    q.pg_star         = log_uniform(gen, 0.3, 60.0);
    q.mu              = law.evaluate({q.I, q.p_star, q.pg_star, 0.0}).mu * (1.0 + eps(gen));
    q.gdot_ratio      = centre ? 0.9 : 0.3;
    q.phi             = 0.6;
    run.points.push_back(q);
  }
  return run;
}



std::vector<EnsembleRun> ensemble(double creep_exponent, double mu_o_shift_of_replica_2 = 0)
{
  std::vector<EnsembleRun> runs;
  for (int replica = 0; replica < 3; ++replica)
    for (int k = 0; k < 3; ++k)
      runs.push_back(
          synthetic_run(k, replica, creep_exponent, replica == 2 ? mu_o_shift_of_replica_2 : 0));
  return runs;
}



CalibrationResult pooled_fit(const std::vector<EnsembleRun> &runs, const FitSettings &s)
{
  std::vector<StatePoint> dry;
  for (const auto &r : runs)
    dry.insert(dry.end(), r.points.begin(), r.points.end());
  return calibrate_rheology(dry, {}, s);
}



const EnsembleCoefficient &coefficient(const EnsembleResult &e, const std::string &name)
{
  for (const auto &c : e.coefficients)
    if (c.name == name)
      return c;
  throw std::out_of_range(name);
}
} // namespace



TEST(Ensemble, SampleStandardDeviation)
{
  // 1, 2, 4: mean 7/3, sum of squares 14/3, / 2 -> sqrt(7/3) = 1.527525231652
  EXPECT_NEAR(sample_standard_deviation({1.0, 2.0, 4.0}), 1.527525231652, 1e-12);
  EXPECT_NEAR(sample_standard_deviation({1.0, NAN, 2.0, 4.0}), 1.527525231652, 1e-12);
  EXPECT_TRUE(std::isnan(sample_standard_deviation({3.0})));
  EXPECT_TRUE(std::isnan(sample_standard_deviation({3.0, NAN})));
}



// Grouping: 3 conditions (rates), 3 replica sets by DEM seed (each set one seed at every rate);
// without seeds the k-th run of each condition in input order.
TEST(Ensemble, ConditionsAndReplicaSets)
{
  auto runs = ensemble(1.0);
  // input order mixed: seeds 13, 11, 12 at rate 0 first
  std::swap(runs[0], runs[6]);
  const auto conditions = group_conditions(runs);
  ASSERT_EQ(conditions.size(), 3u);
  std::string grouping;
  const auto  sets = replica_sets(runs, conditions, &grouping);
  EXPECT_EQ(grouping, "dem_seed");
  ASSERT_EQ(sets.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k)
  {
    ASSERT_EQ(sets[k].size(), 3u);
    for (const std::size_t i : sets[k])
      EXPECT_EQ(*runs[i].dem_seed, static_cast<long long>(11 + k));
  }
  for (auto &r : runs)
    r.dem_seed.reset();
  const auto by_order = replica_sets(runs, conditions, &grouping);
  EXPECT_EQ(grouping, "run order");
  EXPECT_EQ(by_order[0][0], 0u); // the first run of condition 0 (seed 13 after the swap)
  EXPECT_EQ(*ensemble(1.0)[6].dem_seed, 13);
}



// Three rates x three replicas, I* ~ Omega (n = 1): the seed spread is the sample standard
// deviation of the replica fits (each replica refitted here directly with calibrate_rheology()), no
// coefficient of mu_o, mu_inf, I_o is flagged; the creep exponent is recovered, n = 1 +- 0.2, and
// is used.
TEST(Ensemble, SeedSpreadAndCreepExponentRecovered)
{
  const FitSettings s;
  const auto        runs   = ensemble(1.0);
  const auto        pooled = pooled_fit(runs, s);
  const auto        e      = calibrate_ensemble(runs, pooled, s);
  ASSERT_EQ(e.conditions.size(), 3u);
  ASSERT_EQ(e.replicas.size(), 3u);

  // With I* ~ Omega the pooled fit (one I* for three rates) is biased: seen mu_o 0.1669 (+4%),
  // mu_inf 0.405 (+1%), I_o 0.078 (+12%); recovery is asserted on the constant-I* ensemble.
  const auto &mu_o = coefficient(e, "mu_o"), &mu_inf = coefficient(e, "mu_inf"),
             &I_o = coefficient(e, "I_o");
  for (const auto *c : {&mu_o, &mu_inf, &I_o})
    std::cout << c->name << " = " << c->value << " +- " << c->fit_error << ", replicas "
              << c->replica_values[0] << " " << c->replica_values[1] << " " << c->replica_values[2]
              << ", spread " << c->seed_spread << " (" << c->spread_over_fit_error
              << " fit errors)\n";
  ASSERT_TRUE(mu_o.determined && mu_inf.determined && I_o.determined);

  // Replica values = a direct fit of each replica set; spread = their sample std.
  for (std::size_t k = 0; k < 3; ++k)
  {
    std::vector<StatePoint> dry;
    for (const std::size_t i : e.replicas[k])
      dry.insert(dry.end(), runs[i].points.begin(), runs[i].points.end());
    const auto direct = calibrate_rheology(dry, {}, s);
    for (std::size_t i = 0; i < direct.table.size(); ++i)
      if (direct.table[i].determined)
      {
        EXPECT_EQ(e.coefficients[i].replica_values[k], direct.table[i].value)
            << direct.table[i].name;
      }
  }
  for (const auto *c : {&mu_o, &mu_inf, &I_o})
  {
    const double a = c->replica_values[0], b = c->replica_values[1], d = c->replica_values[2];
    const double m = (a + b + d) / 3.0;
    const double direct =
        std::sqrt(((a - m) * (a - m) + (b - m) * (b - m) + (d - m) * (d - m)) / 2.0);
    EXPECT_NEAR(c->seed_spread, direct, 1e-12 * direct) << c->name;
    EXPECT_NEAR(c->spread_over_fit_error, direct / c->fit_error, 1e-9) << c->name;
    EXPECT_FALSE(c->spread_exceeds_3_fit_errors) << c->name;
  }

  const auto q = fit_creep_rate_law(runs, pooled.coefficients, s);
  ASSERT_EQ(q.per_rate.size(), 3u);
  ASSERT_EQ(q.rates_fitted, 3u);
  for (const auto &p : q.per_rate)
    std::cout << "I*(" << p.rotation_frequency << " rev/s) = " << p.I_star << " +- "
              << p.I_star_error << " (" << p.points << " points; generator "
              << I_star_1 * p.rotation_frequency / rates[0] << ")\n";
  std::cout << "n = " << q.exponent << " +- " << q.exponent_error << ", I*_ref = " << q.I_star_ref
            << " at " << q.Omega_ref << " rad/s; " << q.reason << "\n";
  EXPECT_NEAR(q.exponent, 1.0, 0.2);
  EXPECT_TRUE(q.used) << q.reason;
  // Omega_ref: geometric mean of 2 pi f = 2 pi 0.2 rev/s; I*_ref = I*(0.2 rev/s) = 8e-5 within
  // 30% (seen +23%: the per-rate fits hold the biased pooled mu_I, f_p, f_g and alpha1).
  EXPECT_NEAR(q.Omega_ref, 2.0 * M_PI * 0.2, 1e-12);
  EXPECT_NEAR(q.I_star_ref, 8e-5, 0.3 * 8e-5);
}



// The same ensemble with a constant I* (n = 0, I* = 2e-5 at every rate; the thesis values
// otherwise): the pooled fit recovers mu_o, mu_inf, I_o; the exponent is below 0.2 and within 2
// errors of 0, the law not used; a replica with mu_o shifted by +0.02 (12.5%) raises the flag.
TEST(Ensemble, ConstantCreepAndShiftedReplica)
{
  const FitSettings s;
  {
    const auto runs   = ensemble(0.0);
    const auto pooled = pooled_fit(runs, s);
    const auto e      = calibrate_ensemble(runs, pooled, s);
    // The pooled fit recovers the law: mu_o within 0.5%, mu_inf 1%, I_o 3%, I* 2% (1% noise,
    // 3600 points; seen 0.05%, 0.04%, 0.3%, 0.1%), none flagged.
    const rheology::FrictionCoefficients truth;
    for (const auto &[name, value, tolerance] :
         {std::tuple<std::string, double, double>{"mu_o", truth.mu_o, 0.005},
          {"mu_inf", truth.mu_inf, 0.01},
          {"I_o", truth.I_o, 0.03},
          {"I_star", I_star_1, 0.02}})
    {
      const auto &c = coefficient(e, name);
      std::cout << "constant I*: " << name << " = " << c.value << " +- " << c.fit_error << " (true "
                << value << "), spread " << c.seed_spread << " (" << c.spread_over_fit_error
                << " fit errors)\n";
      ASSERT_TRUE(c.determined) << name;
      EXPECT_NEAR(c.value, value, tolerance * value) << name;
      EXPECT_FALSE(c.spread_exceeds_3_fit_errors) << name;
    }
    const auto q = fit_creep_rate_law(runs, pooled.coefficients, s);
    std::cout << "constant I*: n = " << q.exponent << " +- " << q.exponent_error << "; " << q.reason
              << "\n";
    EXPECT_LT(std::abs(q.exponent), 0.2);
    EXPECT_FALSE(q.used) << q.reason;
  }
  const auto  runs   = ensemble(1.0, 0.02);
  const auto  pooled = pooled_fit(runs, s);
  const auto  e      = calibrate_ensemble(runs, pooled, s);
  const auto &mu_o   = coefficient(e, "mu_o");
  std::cout << "shifted replica: mu_o replicas " << mu_o.replica_values[0] << " "
            << mu_o.replica_values[1] << " " << mu_o.replica_values[2] << ", spread "
            << mu_o.seed_spread << " = " << mu_o.spread_over_fit_error << " fit errors\n";
  EXPECT_NEAR(mu_o.replica_values[2] - mu_o.replica_values[0], 0.02, 0.005);
  EXPECT_GT(mu_o.spread_over_fit_error, 3.0);
  EXPECT_TRUE(mu_o.spread_exceeds_3_fit_errors);
}



// A single replica: spread NaN (null in the JSON), flag false, the replica value the pooled one.
TEST(Ensemble, SingleReplica)
{
  const FitSettings              s;
  const std::vector<EnsembleRun> runs{synthetic_run(0, 0, 1.0), synthetic_run(1, 0, 1.0)};
  const auto                     pooled = pooled_fit(runs, s);
  const auto                     e      = calibrate_ensemble(runs, pooled, s);
  EXPECT_EQ(e.conditions.size(), 2u);
  ASSERT_EQ(e.replicas.size(), 1u);
  for (const auto &c : e.coefficients)
  {
    EXPECT_TRUE(std::isnan(c.seed_spread)) << c.name;
    EXPECT_FALSE(c.spread_exceeds_3_fit_errors) << c.name;
    ASSERT_EQ(c.replica_values.size(), 1u);
    if (c.determined)
    {
      EXPECT_EQ(c.replica_values[0], c.value);
    }
  }
}
