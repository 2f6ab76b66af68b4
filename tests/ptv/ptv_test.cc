// Unit tests of granflow_ptv: linking, centre of rotation (Eq. 7.2), the surface-band fit
// (Eq. 7.3 / 7.6), recovery of known parameters from synthetic tracer data, input errors and
// the thesis reference tables.
#include "core/input_error.h"
#include "core/parameter_input.h"
#include "dem_calibration/ptv/analysis.h"
#include "dem_calibration/ptv/centre_fit.h"
#include "dem_calibration/ptv/detections.h"
#include "dem_calibration/ptv/parameters.h"
#include "dem_calibration/ptv/reference_data.h"
#include "dem_calibration/ptv/surface_band.h"
#include "dem_calibration/ptv/synthetic.h"
#include "dem_calibration/ptv/tracking.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

using namespace granflow;
using namespace granflow::ptv;

namespace
{
std::string data_file(const std::string &name)
{
  return std::string(GRANFLOW_PTV_TEST_DATA) + "/" + name;
}

// Parameters as the parameter file would give them (defaults + overrides).
PtvParameters parameters_with(const std::vector<std::string> &overrides)
{
  dealii::ParameterHandler prm;
  PtvParameters::declare_parameters(prm);
  ParameterInput input;
  input.overrides = overrides;
  read_parameters(prm, input);
  PtvParameters p;
  p.parse_parameters(prm);
  return p;
}

std::string write_temp(const std::string &name, const std::string &content)
{
  const auto path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << content;
  return path;
}

template <typename F>
std::string input_error_message(F &&f)
{
  try
  {
    f();
  }
  catch (const InputError &e)
  {
    return e.what();
  }
  return "(no InputError thrown)";
}
} // namespace



// Two tracers, 3 frames, well apart: two tracks of 3 frames.
TEST(Linking, SeparatedTracersGiveOneTrackEach)
{
  std::vector<Detection> d{{0, 10, 10, 0},
                           {0, 50, 50, 0},
                           {1, 11, 10, 0},
                           {1, 50, 51, 0},
                           {2, 12, 10, 0},
                           {2, 50, 52, 0}};
  const auto             tracks = link_tracks(d, 2.0, 2);
  ASSERT_EQ(tracks.size(), 2u);
  for (const auto &t : tracks)
  {
    EXPECT_EQ(t.length(), 3u);
    EXPECT_EQ(t.first_frame, 0);
  }
}

// Two candidates within the search radius: ambiguous, so no link (unique matches only); a
// missing frame ends the track.
TEST(Linking, AmbiguousAndGappedCasesAreNotLinked)
{
  std::vector<Detection> ambiguous{{0, 10, 10, 0}, {1, 11, 10, 0}, {1, 9.5, 10, 0}};
  EXPECT_TRUE(link_tracks(ambiguous, 2.0, 2).empty());
  // Reverse ambiguity: two detections of frame 0 within reach of one of frame 1.
  std::vector<Detection> reverse{{0, 10, 10, 0}, {0, 12.5, 10, 0}, {1, 11.2, 10, 0}};
  EXPECT_TRUE(link_tracks(reverse, 2.0, 2).empty());
  std::vector<Detection> gap{{0, 10, 10, 0}, {2, 10, 10, 0}};
  EXPECT_TRUE(link_tracks(gap, 2.0, 2).empty());
}

// Synthetic data with ground truth: at the documented maximum displacement (2 px > largest step
// 0.83 px + noise; ring spacing 7.5 px > 2 px + step) not one link joins two different tracers,
// and most true links are found (missing detections end tracks).
TEST(Linking, NoFalseLinksOnSyntheticData)
{
  SyntheticSpec spec;
  spec.n_frames      = 60;
  const auto  data   = generate_synthetic_detections(spec);
  const auto  tracks = link_tracks(data.detections, 2.0, 2);
  std::size_t links = 0, false_links = 0;
  for (const auto &t : tracks)
    for (std::size_t n = 1; n < t.length(); ++n, ++links)
      false_links += data.tracer_id[t.detections[n]] != data.tracer_id[t.detections[n - 1]];
  // True links possible: consecutive detections of the same tracer.
  std::map<std::pair<int, int>, bool> seen;
  for (std::size_t i = 0; i < data.detections.size(); ++i)
    seen[{data.tracer_id[i], data.detections[i].frame}] = true;
  std::size_t possible = 0;
  for (const auto &s : seen)
    possible += seen.count({s.first.first, s.first.second + 1});
  std::cout << "links " << links << " of " << possible << " possible, false " << false_links
            << "\n";
  EXPECT_EQ(false_links, 0u);
  EXPECT_GT(static_cast<double>(links), 0.95 * possible);
}

// Rigid rotation about (0.03, -0.02) without noise: Eq. 7.2 gives the centre to round-off.
TEST(CentreFit, ExactForRigidRotation)
{
  const Vec2        c{0.03, -0.02};
  std::vector<Vec2> r, v;
  for (int i = 0; i < 50; ++i)
  {
    const double R = 0.02 + 0.001 * i, th = 0.3 * i, Om = 1.0 + 0.1 * (i % 7);
    r.push_back({c[0] + R * std::cos(th), c[1] + R * std::sin(th)});
    v.push_back({-Om * R * std::sin(th), Om * R * std::cos(th)});
  }
  const auto fit = fit_rotation_centre(r, v);
  EXPECT_NEAR(fit.centre[0], c[0], 1e-12);
  EXPECT_NEAR(fit.centre[1], c[1], 1e-12);
}

// Noise-free Eq. 7.6 profile: every parameter back to 1e-7 relative.
TEST(SurfaceBandFit, RecoversNoiseFreeProfile)
{
  const SurfaceBandModel truth{0.9, 0.062, 0.0185, 0.15};
  OmegaProfile           p;
  for (int i = 0; i < 80; ++i)
  {
    const double r = 0.02 + 0.001 * i;
    p.r.push_back(r);
    p.omega.push_back(truth(r));
    p.error.push_back(0.01);
    p.n_samples.push_back(10);
  }
  const auto fit = fit_surface_band(p, true, 200);
  EXPECT_NEAR(fit.model.amplitude, 0.9, 1e-7);
  EXPECT_NEAR(fit.model.R_c, 0.062, 0.062e-7);
  EXPECT_NEAR(fit.model.W, 0.0185, 0.0185e-7);
  EXPECT_NEAR(fit.model.slip, 0.15, 1e-7);
  // Without slip (Eq. 7.3) on an s = 0 profile.
  const SurfaceBandModel no_slip{1.0, 0.07, 0.008, 0.0};
  for (std::size_t i = 0; i < p.r.size(); ++i)
    p.omega[i] = no_slip(p.r[i]);
  const auto fit3 = fit_surface_band(p, false, 200);
  EXPECT_NEAR(fit3.model.R_c, 0.07, 1e-9);
  EXPECT_NEAR(fit3.model.W, 0.008, 1e-9);
  EXPECT_EQ(fit3.model.slip, 0.0);
}

// The synthetic experiment of parameter_files/ptv_synthetic.prm (defaults of SyntheticSpec,
// seed 20180101, 0.2 px noise, 5 % missed detections): the centre of rotation, f/f_e, R_c, W
// and slip are recovered within 3 standard errors.
TEST(Synthetic, RecoversTrueParametersWithinThreeStandardErrors)
{
  const SyntheticSpec spec;
  const auto          data   = generate_synthetic_detections(spec);
  const auto          p      = parameters_with({});
  const auto          result = analyse_detections(data.detections, p);
  const auto         &m      = result.fit.model;
  auto                report = [](const char *name, double value, double truth, double se)
  {
    std::cout << name << " = " << value << " +- " << se << " (true " << truth << ", "
              << (value - truth) / se << " SE)\n";
    EXPECT_LT(std::abs(value - truth), 3.0 * se) << name;
  };
  report("centre x [px]", result.centre_px[0], spec.centre_px[0], result.centre_px_error[0]);
  report("centre y [px]", result.centre_px[1], spec.centre_px[1], result.centre_px_error[1]);
  report("f/f_e", m.amplitude, spec.band.amplitude, result.amplitude_error);
  report("R_c [m]", m.R_c, spec.band.R_c, result.R_c_error);
  report("W [m]", result.W, spec.band.W, result.W_error);
  report("slip", m.slip, spec.band.slip, result.slip_error);
  // The errors must be informative, not just wide: R_c to better than 0.5 mm, W to 0.5 mm.
  EXPECT_LT(result.R_c_error, 0.5e-3);
  EXPECT_LT(result.W_error, 0.5e-3);
  EXPECT_GT(result.fit.reduced_chi2, 0.5);
  EXPECT_LT(result.fit.reduced_chi2, 2.0);
}

// The standard errors are calibrated: over 8 seeds the rms of (estimate - truth)/SE of R_c, W,
// slip and the centre lies in [0.3, 1.7] (1 for exact errors; 8 samples scatter by ~25 %).
TEST(Synthetic, StandardErrorsAreCalibratedOverSeeds)
{
  const auto                    p = parameters_with({});
  std::map<std::string, double> sum_sq;
  const int                     n_seeds = 8;
  for (int k = 0; k < n_seeds; ++k)
  {
    SyntheticSpec spec;
    spec.seed         = 1000 + k;
    const auto data   = generate_synthetic_detections(spec);
    const auto result = analyse_detections(data.detections, p);
    auto       pull   = [&](const std::string &name, double v, double t, double se)
    { sum_sq[name] += (v - t) * (v - t) / (se * se); };
    pull("x_c", result.centre_px[0], spec.centre_px[0], result.centre_px_error[0]);
    pull("y_c", result.centre_px[1], spec.centre_px[1], result.centre_px_error[1]);
    pull("R_c", result.fit.model.R_c, spec.band.R_c, result.R_c_error);
    pull("W", result.W, spec.band.W, result.W_error);
    pull("slip", result.fit.model.slip, spec.band.slip, result.slip_error);
  }
  for (const auto &[name, s] : sum_sq)
  {
    const double rms = std::sqrt(s / n_seeds);
    std::cout << "rms pull " << name << " = " << rms << "\n";
    EXPECT_GT(rms, 0.3) << name;
    EXPECT_LT(rms, 1.7) << name;
  }
}

// The thesis route: profile from the 100 x 100 coarse-grained grid, W corrected for the kernel
// (w = 2 mm). Grid nodes are correlated, so only absolute tolerances are asserted:
// R_c and W within 0.5 mm, slip within 0.02.
TEST(Synthetic, GridProfileRecoversBand)
{
  const SyntheticSpec spec;
  const auto          data = generate_synthetic_detections(spec);
  const auto result = analyse_detections(data.detections, parameters_with({"Profile/Source=grid"}));
  std::cout << "grid: R_c = " << result.fit.model.R_c << " W = " << result.W << " (fitted "
            << result.fit.model.W << ") slip = " << result.fit.model.slip << "\n";
  EXPECT_NEAR(result.fit.model.R_c, spec.band.R_c, 0.5e-3);
  EXPECT_NEAR(result.W, spec.band.W, 0.5e-3);
  EXPECT_NEAR(result.fit.model.slip, spec.band.slip, 0.02);
  EXPECT_GT(result.fit.model.W, result.W); // the kernel widened the raw fit
}

// Same seed, same data; the file round trip keeps the detections (3 decimals).
TEST(Synthetic, DeterministicAndRoundTrips)
{
  const SyntheticSpec spec;
  const auto a = generate_synthetic_detections(spec), b = generate_synthetic_detections(spec);
  ASSERT_EQ(a.detections.size(), b.detections.size());
  EXPECT_EQ(a.detections[100].x, b.detections[100].x);
  const auto path = write_temp("ptv_roundtrip.csv", detections_to_csv(a.detections, {"test"}));
  const auto back = read_detections_csv(path);
  ASSERT_EQ(back.size(), a.detections.size());
  EXPECT_EQ(back[7].frame, a.detections[7].frame);
  EXPECT_NEAR(back[7].x, a.detections[7].x, 5e-4);
  EXPECT_NEAR(back[7].y, a.detections[7].y, 5e-4);
}

TEST(InputErrors, DetectionsFile)
{
  const auto no_y = write_temp("ptv_no_y.csv", "frame,x,intensity\n0,1,2\n");
  EXPECT_NE(input_error_message([&] { read_detections_csv(no_y); }).find("no column 'y'"),
            std::string::npos);
  const auto bad = write_temp("ptv_bad.csv", "Frame,X,Y\n0,1,2\n1,abc,3\n");
  EXPECT_NE(input_error_message([&] { read_detections_csv(bad); }).find("line 3: column 'x'"),
            std::string::npos);
  const auto frac = write_temp("ptv_frac.csv", "frame,x,y\n0.5,1,2\n");
  EXPECT_NE(input_error_message([&] { read_detections_csv(frac); }).find("integer"),
            std::string::npos);
  const auto empty = write_temp("ptv_empty.csv", "frame,x,y\n");
  EXPECT_NE(input_error_message([&] { read_detections_csv(empty); }).find("no detection"),
            std::string::npos);
  EXPECT_NE(input_error_message([&] { read_detections_csv("/nonexistent/d.csv"); })
                .find("Input/Detections file"),
            std::string::npos);
  // Column order and case are free, extra columns ignored.
  const auto free_order = write_temp("ptv_order.csv", "# comment\nY,extra,X,FRAME\n2,9,1,4\n");
  const auto d          = read_detections_csv(free_order);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].frame, 4);
  EXPECT_EQ(d[0].x, 1.0);
  EXPECT_EQ(d[0].y, 2.0);
}

TEST(InputErrors, ParametersNameTheEntry)
{
  for (const std::string entry : {"Input/Frame rate", "Input/Pixel size"})
  {
    EXPECT_NE(input_error_message([&] { parameters_with({entry + "=0"}); }).find(entry),
              std::string::npos)
        << entry;
    EXPECT_NE(input_error_message([&] { parameters_with({entry + "=-1"}); }).find(entry),
              std::string::npos)
        << entry;
  }
  EXPECT_NE(input_error_message([&] { parameters_with({"Fit/Rotation frequency=0"}); })
                .find("Fit/Rotation frequency"),
            std::string::npos);
  EXPECT_NE(input_error_message([&] { parameters_with({"Linking/Maximum displacement=0"}); })
                .find("Linking/Maximum displacement"),
            std::string::npos);
  EXPECT_NE(input_error_message(
                [&] {
                  parameters_with({"Profile/Minimum radius=0.05", "Profile/Maximum radius=0.04"});
                })
                .find("Profile/Maximum radius"),
            std::string::npos);
}

// Thesis Tables 7.1-7.4 shipped as reference data: 27 rows, spot values in SI.
TEST(ReferenceData, ThesisTablesLoad)
{
  const auto bands = read_reference_surface_bands(data_file("experiment_surface_bands.csv"));
  ASSERT_EQ(bands.size(), 27u);
  std::map<std::string, int> per_table;
  for (const auto &b : bands)
    ++per_table[b.source];
  EXPECT_EQ(per_table["Table 7.1"], 12);
  EXPECT_EQ(per_table["Table 7.2"], 5);
  EXPECT_EQ(per_table["Table 7.3"], 5);
  EXPECT_EQ(per_table["Table 7.4"], 5);
  // Table 7.1, experiment 1, H = 13 mm.
  EXPECT_DOUBLE_EQ(bands[0].H, 13e-3);
  EXPECT_DOUBLE_EQ(bands[0].W, 6.17e-3);
  EXPECT_DOUBLE_EQ(bands[0].R_c, 81.92e-3);
  EXPECT_TRUE(std::isnan(bands[0].slip));
  // Table 7.3, glycerol S* = 0.08: W = 18.45 mm, R_c = 62.2 mm, slip 0.15.
  const auto &g = bands[18];
  EXPECT_EQ(g.source, "Table 7.3");
  EXPECT_DOUBLE_EQ(g.saturation, 0.08);
  EXPECT_DOUBLE_EQ(g.W, 18.45e-3);
  EXPECT_DOUBLE_EQ(g.R_c, 62.2e-3);
  EXPECT_DOUBLE_EQ(g.slip, 0.15);
  EXPECT_DOUBLE_EQ(g.f, 0.03);
}

// The same detections read with the image y axis up: the motion appears clockwise (mirror
// image), the automatic rotation sense finds it, and centre (px) and band are unchanged.
TEST(Synthetic, MirroredImageGivesSameBand)
{
  const SyntheticSpec spec;
  const auto          data = generate_synthetic_detections(spec);
  const auto          down = analyse_detections(data.detections, parameters_with({}));
  const auto up = analyse_detections(data.detections, parameters_with({"Input/Image y axis=up"}));
  EXPECT_EQ(down.sense, 1.0);
  EXPECT_EQ(up.sense, -1.0);
  EXPECT_NEAR(up.centre_px[0], down.centre_px[0], 1e-6);
  EXPECT_NEAR(up.centre_px[1], down.centre_px[1], 1e-6);
  EXPECT_NEAR(up.fit.model.R_c, down.fit.model.R_c, 1e-9);
  EXPECT_NEAR(up.W, down.W, 1e-9);
  EXPECT_NEAR(up.fit.model.slip, down.fit.model.slip, 1e-7);
}

// Dry case of thesis Table 7.2 (H = 36 mm, f = 0.03 rps: R_c = 67.4 mm, W = 7.9 mm, no slip)
// as synthetic data, fitted with Eq. 7.3: R_c, W and f/f_e within 3 standard errors.
TEST(Synthetic, DryBandWithEquation73)
{
  SyntheticSpec spec;
  spec.band         = {1.0, 0.0674, 0.0079, 0.0};
  const auto data   = generate_synthetic_detections(spec);
  const auto result = analyse_detections(data.detections, parameters_with({"Fit/Model=erf"}));
  std::cout << "dry: R_c = " << result.fit.model.R_c << " +- " << result.R_c_error
            << ", W = " << result.W << " +- " << result.W_error
            << ", f/f_e = " << result.fit.model.amplitude << " +- " << result.amplitude_error
            << "\n";
  EXPECT_FALSE(result.fit.slip_fitted);
  EXPECT_EQ(result.fit.model.slip, 0.0);
  EXPECT_LT(std::abs(result.fit.model.R_c - 0.0674), 3.0 * result.R_c_error);
  EXPECT_LT(std::abs(result.W - 0.0079), 3.0 * result.W_error);
  EXPECT_LT(std::abs(result.fit.model.amplitude - 1.0), 3.0 * result.amplitude_error);
}
