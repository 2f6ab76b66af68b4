// The DEM liquid front (coarse-grained, dem_calibration) and the continuum one (granflow
// migrate) are the same Eq. 6.2: identical results on the same profiles.
#include "dem_calibration/calibration/liquid_front.h"
#include "solver/migration/liquid_front.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

TEST(PlanarLiquidFront, DemAndContinuumUseTheSameEquation62)
{
  std::mt19937_64                        rng(7);
  std::uniform_real_distribution<double> noise(-1, 1);
  for (int trial = 0; trial < 50; ++trial)
  {
    // a depleted band with two peaks on its flanks, plus noise, on a grid not centred at 0
    std::vector<double> x, Q;
    const double        Q0 = 0.005, W = 0.006 + 0.002 * noise(rng), c = 0.001 * noise(rng);
    for (int k = 0; k <= 132; ++k)
    {
      const double xi = -0.033 + 0.0005 * k, u = (xi - c) / W;
      x.push_back(xi);
      Q.push_back(Q0 * (1 + (2 * u * u - 1) * std::exp(-u * u)) + 0.1 * Q0 * noise(rng));
    }
    const auto a = granflow::calibration::liquid_front_eq62(x, Q, c, Q0);
    const auto b = granflow::migration::liquid_front(x, Q, c, Q0);
    EXPECT_DOUBLE_EQ(a.left.centroid, b.left.centroid);
    EXPECT_DOUBLE_EQ(a.right.centroid, b.right.centroid);
    EXPECT_DOUBLE_EQ(a.left.peak, b.left.peak);
    EXPECT_DOUBLE_EQ(a.right.peak, b.right.peak);
    EXPECT_DOUBLE_EQ(a.Q_max, b.Q_max);
    EXPECT_DOUBLE_EQ(a.Q_min, b.Q_min);
  }
  // the analytic first lobe: Qt ~ (2u^2 - 1) e^{-u^2} for u > 1/sqrt(2) has its centroid at
  // sqrt(2) W (docs/migration.md)
  std::vector<double> x, Q;
  const double        W = 0.005;
  for (int k = 0; k <= 20000; ++k)
  {
    const double xi = -0.05 + 5e-6 * k, u = xi / W;
    x.push_back(xi);
    Q.push_back(1 + (2 * u * u - 1) * std::exp(-u * u));
  }
  // ... its peak where d/du [(2u^2 - 1) e^{-u^2}] = 0, u^2 = 3/2 (Sec. 6.4: x_c(t -> 0) =
  // sqrt(1.5) W), Q_max = 1 + 2 e^{-3/2}, Q_min = 0 at u = 0: each implementation against the
  // analytic numbers, not only against the other.
  const auto a           = granflow::calibration::liquid_front_eq62(x, Q, 0, 1);
  const auto b           = granflow::migration::liquid_front(x, Q, 0, 1);
  const auto expect_lobe = [W](const double centroid, const double peak)
  {
    EXPECT_NEAR(std::abs(centroid) / W, std::sqrt(2.0), 1e-4);
    EXPECT_NEAR(std::abs(peak) / W, std::sqrt(1.5), 1e-3);
  };
  expect_lobe(a.left.centroid, a.left.peak);
  expect_lobe(a.right.centroid, a.right.peak);
  expect_lobe(b.left.centroid, b.left.peak);
  expect_lobe(b.right.centroid, b.right.peak);
  for (const double q_max : {a.Q_max, b.Q_max})
    EXPECT_NEAR(q_max, 1 + 2 * std::exp(-1.5), 1e-5);
  for (const double q_min : {a.Q_min, b.Q_min})
    EXPECT_NEAR(q_min, 0.0, 1e-8);
}
