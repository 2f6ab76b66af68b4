// liquid_front.csv / liquid_profiles.csv of granflow cg on hand-made windows: the reference
// window is the first at or after 'Reference time', 'liquid per particle' divides the carried
// liquid by the number density (so a denser packing is no front) and 'Fold sides' averages the
// two sides of the band.
#include "core/input_error.h"
#include "dem_calibration/calibration/cg_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

using namespace granflow::calibration;

namespace
{
// x = -2 .. 2 mm (1 mm apart), z = 0 and 1 mm; one particle per m^3 unit carrying Q_0.
WindowFields window(const double t, const double Q0)
{
  WindowFields w;
  w.time = t, w.n_snapshots = 1;
  w.grid.r_min = -2e-3, w.grid.r_max = 2e-3, w.grid.n_r = 5;
  w.grid.z_min = 0, w.grid.z_max = 1e-3, w.grid.n_z = 2;
  const std::size_t n = w.grid.size();
  w.films.assign(n, 0.0), w.bridges.assign(n, Q0), w.carried.assign(n, Q0);
  w.volume_fraction.assign(n, 0.6), w.number_density.assign(n, 1.0), w.omega.assign(n, 0.0);
  return w;
}

// rows of a CSV string (comment lines skipped) as name -> column
std::map<std::string, std::vector<std::string>> columns(const std::string &csv)
{
  std::istringstream                              in(csv);
  std::string                                     line;
  std::vector<std::string>                        names;
  std::map<std::string, std::vector<std::string>> out;
  while (std::getline(in, line))
  {
    if (line.empty() || line[0] == '#')
      continue;
    std::vector<std::string> cells;
    std::stringstream        ss(line);
    for (std::string c; std::getline(ss, c, ',');)
      cells.push_back(c);
    if (names.empty())
      names = cells;
    else
      for (std::size_t k = 0; k < cells.size(); ++k)
        out[names[k]].push_back(cells[k]);
  }
  return out;
}
} // namespace

TEST(PlanarLiquidFront, ReferenceWindowPerParticleAndFoldedSides)
{
  const double              Q0 = 0.005;
  std::vector<WindowFields> windows{window(0.1, Q0), window(1.1, Q0), window(2.1, Q0)};
  // the first window is off (films turning into bridges): it must not be the reference
  for (double &c : windows[0].carried)
    c = 0.5 * Q0;
  // last window: +10 % liquid per particle at x = +1 mm (both rows); at x = -2 mm the packing
  // is twice as dense, carrying twice the liquid per volume but the same per particle
  WindowFields &w = windows[2];
  for (unsigned int kz = 0; kz < 2; ++kz)
  {
    w.carried[kz * 5 + 3] *= 1.1, w.bridges[kz * 5 + 3] *= 1.1;
    w.carried[kz * 5 + 0] *= 2.0, w.bridges[kz * 5 + 0] *= 2.0, w.number_density[kz * 5 + 0] = 2;
  }
  CGFields averaged;
  averaged.grid = w.grid;
  averaged.nodes.resize(w.grid.size()); // no valid nodes: W = nan

  LiquidFrontOptions options;
  options.reference_time = 1.0;
  options.per_particle   = true;
  options.fold_sides     = true;
  const auto tables      = liquid_front_tables(windows, averaged, {0.5e-3}, options);
  auto       fronts      = columns(tables.fronts);
  ASSERT_EQ(fronts["t"].size(), 2u); // the reference window and the last one
  EXPECT_DOUBLE_EQ(std::stod(fronts["t_reference"][0]), 1.1);
  EXPECT_DOUBLE_EQ(std::stod(fronts["Q_0"][1]), Q0);
  // folded: +5 % at |x| = 1 mm on both sides, a triangle of Qt with its centroid at 1 mm
  EXPECT_NEAR(std::stod(fronts["x_c_right"][1]), 1e-3, 1e-12);
  EXPECT_NEAR(std::stod(fronts["x_c_left"][1]), 1e-3, 1e-12);
  EXPECT_NEAR(std::stod(fronts["Q_max"][1]) / Q0, 1.05, 1e-12);
  auto profiles = columns(tables.profiles);
  ASSERT_EQ(profiles["Q"].size(), 10u);                      // 2 windows x 5 samples
  EXPECT_NEAR(std::stod(profiles["Q"][5]) / Q0, 1.0, 1e-12); // x = -2 mm: no change per grain

  // per volume, one-sided: the denser packing at x = -2 mm is a front on the left
  options.per_particle = false;
  options.fold_sides   = false;
  fronts               = columns(liquid_front_tables(windows, averaged, {0.5e-3}, options).fronts);
  EXPECT_NEAR(std::stod(fronts["x_c_left"][1]), 2e-3, 1e-12);
  EXPECT_NEAR(std::stod(fronts["x_c_right"][1]), 1e-3, 1e-12);

  options.reference_time = 5.0; // after the last window
  EXPECT_THROW(liquid_front_tables(windows, averaged, {0.5e-3}, options), granflow::InputError);
}
