// Band comparison: interpolation to common heights and the summary statistics.
#include "core/csv_table.h"
#include "core/input_error.h"
#include "dem_calibration/compare/band_comparison.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace granflow;
using namespace granflow::compare;

namespace
{
const std::string data = GRANFLOW_COMPARE_TEST_DATA;
}



TEST(BandTable, ReadsAndInterpolates)
{
  const auto band = BandTable::read(data + "/continuum/shear_band.csv");
  ASSERT_EQ(band.size(), 9u);
  EXPECT_NEAR(band.R_c_at(0.0125), 0.085 - 0.3 * 0.0125, 1e-15); // linear data: exact
  EXPECT_NEAR(band.W_at(0.0125), 0.002 + 0.15 * 0.0125, 1e-15);
  EXPECT_TRUE(std::isnan(band.R_c_at(0.05)));
  EXPECT_THROW(BandTable::read(data + "/missing.csv"), InputError);
}



TEST(BandComparison, KnownOffsets)
{
  const auto continuum = BandTable::read(data + "/continuum/shear_band.csv");
  const auto dem       = BandTable::read(data + "/dem/dem_shear_band.csv");
  // DEM: R_c shifted by +1 mm, W 10% wider, heights 4..36 mm: common continuum heights 5..35 mm
  const auto result = compare_bands(continuum, dem, {}, 1.5, 1.2);
  EXPECT_EQ(result.summary["n_common_heights"].get<int>(), 7);
  EXPECT_NEAR(result.summary["max_abs_dR_c_m"].get<double>(), 1e-3, 1e-12);
  EXPECT_NEAR(result.summary["rms_dR_c_m"].get<double>(), 1e-3, 1e-12);
  // |W - 1.1 W| / (1.1 W) = 0.1 / 1.1
  EXPECT_NEAR(result.summary["mean_relative_width_error"].get<double>(), 0.1 / 1.1, 1e-12);
  EXPECT_NEAR(result.summary["torque_ratio_continuum_over_dem"].get<double>(), 1.25, 1e-15);
  EXPECT_EQ(result.table.n_rows(), 7u);
  EXPECT_NEAR(result.table.column("R_c_error_dem")[0], 2e-4, 1e-15);
}



TEST(BandComparison, ExperimentFiles)
{
  const auto ptv = read_surface_bands(data + "/surface_band.csv", 0.04);
  ASSERT_EQ(ptv.size(), 1u);
  EXPECT_EQ(ptv[0].label, "ptv_synthetic");
  EXPECT_NEAR(ptv[0].R_c, 0.0735, 1e-15);
  EXPECT_NEAR(ptv[0].W_error, 0.0006, 1e-15);
  // reference table in mm: only the H = 40 mm row matches
  const auto table = read_surface_bands(data + "/thesis_tables.csv", 0.04);
  ASSERT_EQ(table.size(), 1u);
  EXPECT_NEAR(table[0].R_c, 0.066, 1e-15);
  EXPECT_NEAR(table[0].W, 0.009, 1e-15);
  EXPECT_THROW(read_surface_bands(data + "/thesis_tables.csv", 0.1), InputError);
  const auto continuum = BandTable::read(data + "/continuum/shear_band.csv");
  const auto result    = compare_bands(continuum, std::nullopt, ptv, std::nullopt, std::nullopt);
  // continuum surface R_c = 0.085 - 0.3 * 0.04 = 0.073
  EXPECT_NEAR(
      result.summary["experiment"][0]["dR_c_continuum"].get<double>(), 0.073 - 0.0735, 1e-15);
}



TEST(CsvTable, RoundTripAndErrors)
{
  CsvTable t({"a", "b"});
  t.add_row({1.5, std::nan("")});
  t.add_row({0.1, 2e-300});
  const std::string text = t.to_string({"units: m"});
  EXPECT_EQ(text.substr(0, 10), "# units: m");
  const std::string path = ::testing::TempDir() + "/granflow_table.csv";
  {
    std::FILE *f = std::fopen(path.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  const auto back = CsvTable::read(path);
  EXPECT_EQ(back.column("a")[1], 0.1); // 17 digits: exact round trip
  EXPECT_EQ(back.column("b")[1], 2e-300);
  EXPECT_TRUE(std::isnan(back.column("b")[0]));
  EXPECT_THROW(back.column("c"), InputError);
}



TEST(BandComparison, DemTorqueFromTorqueCsv)
{
  // torque.csv of a granflow dem run: full-cell torques -1, -2, -3, -4 N m at shear times 0,
  // 0.1, 0.2, 0.3 s. From 0.15 s: mean |T| = 3.5; default (second half, >= 0.15 s): the same;
  // from 0: 2.5. A window past the end is an input error.
  const std::string dir = std::string(GRANFLOW_COMPARE_TEST_WORK) + "/dem_torque_run";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/torque.csv")
      << "# units: t, shear_time [s]; torque_* [N m]\n"
      << "t,torque_rotating,torque_static,torque_rotating_full_cell,torque_static_full_cell,"
         "shear_time\n"
      << "0.5,-0.1,0.1,-1,1,0\n0.6,-0.2,0.2,-2,2,0.1\n0.7,-0.3,0.3,-3,3,0.2\n"
      << "0.8,-0.4,0.4,-4,4,0.3\n";
  const auto late = read_dem_torque(dir, 0.15);
  EXPECT_NEAR(late.torque_Nm, 3.5, 1e-15);
  EXPECT_EQ(late.n_rows, 2u);
  const auto half = read_dem_torque(dir, -1.0);
  EXPECT_NEAR(half.start_s, 0.15, 1e-15);
  EXPECT_NEAR(half.torque_Nm, 3.5, 1e-15);
  EXPECT_NEAR(read_dem_torque(dir, 0.0).torque_Nm, 2.5, 1e-15);
  EXPECT_THROW(read_dem_torque(dir, 0.5), InputError);
  // the ratio of the magnitudes: a continuum torque of +2.8 N m against that DEM run
  const auto continuum = BandTable::read(data + "/continuum/shear_band.csv");
  const auto result    = compare_bands(continuum, std::nullopt, {}, 2.8, late.torque_Nm);
  EXPECT_NEAR(result.summary["torque_ratio_continuum_over_dem"].get<double>(), 0.8, 1e-15);
  const auto negative = compare_bands(continuum, std::nullopt, {}, 2.8, -late.torque_Nm);
  EXPECT_NEAR(negative.summary["torque_ratio_continuum_over_dem"].get<double>(), 0.8, 1e-15);
}
