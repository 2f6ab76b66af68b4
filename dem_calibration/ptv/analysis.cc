#include "dem_calibration/ptv/analysis.h"

#include "core/build_info.h"
#include "core/input_error.h"
#include "core/parameter_helpers.h"
#include "core/run_directory.h"
#include "dem_calibration/ptv/tracking.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

namespace granflow::ptv
{
PtvResult analyse_detections(const std::vector<Detection> &detections,
                             const PtvParameters          &parameters)
{
  PtvResult result;
  result.n_detections = detections.size();
  std::set<int> frames;
  for (const auto &d : detections)
    frames.insert(d.frame);
  result.n_frames = frames.size();

  // Trajectories and velocities (Sec. 7.3.1).
  const auto tracks =
      link_tracks(detections, parameters.max_displacement, parameters.min_track_length);
  result.n_tracks = tracks.size();
  if (tracks.empty())
    throw ComputationError("No track of at least " + std::to_string(parameters.min_track_length) +
                           " frames: check 'Linking/Maximum displacement' (" +
                           std::to_string(parameters.max_displacement) +
                           " px) against the tracer step per frame.");
  double total_length = 0.0;
  for (const auto &t : tracks)
    total_length += t.length();
  result.mean_track_length = total_length / tracks.size();

  const ImageScale scale{parameters.pixel_size, parameters.y_axis_down};
  const auto       samples =
      velocity_samples(tracks, scale, parameters.frame_rate, parameters.velocity_step);
  result.n_samples = samples.size();
  if (samples.empty())
    throw ComputationError("No velocity sample: tracks are shorter than 2 'Linking/Velocity "
                           "step' + 1 frames.");

  // Centre of rotation (Eq. 7.2).
  if (parameters.fit_centre)
    result.centre =
        fit_rotation_centre(tracks, scale, parameters.frame_rate, parameters.segment_frames);
  else
  {
    result.centre.centre    = scale.to_physical({parameters.centre_x_px, parameters.centre_y_px});
    result.centre.n_samples = 0;
  }
  result.centre_px       = scale.to_image(result.centre.centre);
  result.centre_px_error = {result.centre.standard_error[0] / parameters.pixel_size,
                            result.centre.standard_error[1] / parameters.pixel_size};
  result.sense           = parameters.rotation_sense != 0
                               ? parameters.rotation_sense
                               : detect_rotation_sense(samples, result.centre.centre);

  // Coarse-grained surface velocity (Sec. 7.3.2), the azimuthal profile omega(r) about a
  // centre, and its fit (Eq. 7.3 / 7.6) with the width reported free of the kernel.
  result.grid =
      coarse_grain(samples, parameters.grid_points, parameters.kernel_width, parameters.cutoff);
  struct Band
  {
    OmegaProfile   profile;
    SurfaceBandFit fit;
    double         W, W_error;
  };
  auto band_about = [&](const Vec2 &centre)
  {
    Band                band;
    const RadialSamples radial =
        parameters.profile_from_grid
            ? radial_samples(result.grid, centre, parameters.rotation_frequency, result.sense, 0.0)
            : radial_samples(samples, centre, parameters.rotation_frequency, result.sense);
    band.profile = bin_profile(radial,
                               parameters.r_min,
                               parameters.r_max,
                               parameters.bin_width,
                               parameters.min_bin_samples);
    band.fit     = fit_surface_band(band.profile, parameters.fit_slip, parameters.max_iterations);
    band.W       = band.fit.model.W;
    band.W_error = band.fit.W_error;
    if (parameters.profile_from_grid)
    {
      // The kernel exp(-x^2/w^2) widens an erf of width W to sqrt(W^2 + w^2).
      const double w = parameters.kernel_width;
      if (!(band.fit.model.W > w))
        throw ComputationError("Profile from the grid: fitted width " +
                               std::to_string(band.fit.model.W) +
                               " m is not larger than the kernel width " + std::to_string(w) +
                               " m; lower 'Coarse graining/Kernel width' or use "
                               "'Profile/Source = tracers'.");
      band.W       = std::sqrt(band.fit.model.W * band.fit.model.W - w * w);
      band.W_error = band.fit.W_error * band.fit.model.W / band.W;
    }
    return band;
  };

  const Band band = band_about(result.centre.centre);
  result.profile  = band.profile;
  result.fit      = band.fit;
  result.W        = band.W;

  // Propagate the centre's standard errors: half the change of each parameter between re-fits
  // at centre +- one standard error, per direction, added in quadrature.
  if (parameters.fit_centre)
    for (int d = 0; d < 2; ++d)
    {
      Vec2 plus = result.centre.centre, minus = result.centre.centre;
      plus[d] += result.centre.standard_error[d];
      minus[d] -= result.centre.standard_error[d];
      const Band   p = band_about(plus), m = band_about(minus);
      const double da               = 0.5 * (p.fit.model.amplitude - m.fit.model.amplitude);
      const double dR               = 0.5 * (p.fit.model.R_c - m.fit.model.R_c);
      const double dW               = 0.5 * (p.W - m.W);
      const double ds               = 0.5 * (p.fit.model.slip - m.fit.model.slip);
      result.amplitude_error_centre = std::hypot(result.amplitude_error_centre, da);
      result.R_c_error_centre       = std::hypot(result.R_c_error_centre, dR);
      result.W_error_centre         = std::hypot(result.W_error_centre, dW);
      result.slip_error_centre      = std::hypot(result.slip_error_centre, ds);
    }
  result.amplitude_error = std::hypot(band.fit.amplitude_error, result.amplitude_error_centre);
  result.R_c_error       = std::hypot(band.fit.R_c_error, result.R_c_error_centre);
  result.W_error         = std::hypot(band.W_error, result.W_error_centre);
  result.slip_error      = std::hypot(band.fit.slip_error, result.slip_error_centre);
  return result;
}



std::string surface_band_csv(const PtvResult &result, const PtvParameters &parameters)
{
  const auto  &m   = result.fit.model;
  const double f   = parameters.rotation_frequency;
  const double f_e = f / m.amplitude;
  // d f_e = f / a^2 d a
  const double       f_e_error = f * result.amplitude_error / (m.amplitude * m.amplitude);
  std::ostringstream out;
  out << "# units: source, model [-]; H [m] (nan: not given); f, f_e, f_e_error [rev/s]; R_c, "
         "R_c_error, W, W_error [m]; slip, slip_error [-]; x_c, x_c_error, y_c, y_c_error [m] "
         "(centre of rotation, physical frame); n_tracks, n_samples, n_bins [-]; "
         "reduced_chi2, fit_rms [-]\n"
      << "source,model,H,f,R_c,R_c_error,W,W_error,slip,slip_error,f_e,f_e_error,x_c,x_c_error,y_c,"
         "y_c_error,n_tracks,n_samples,n_bins,reduced_chi2,fit_rms\n";
  out << parameters.source_label << ',' << (result.fit.slip_fitted ? "eq7.6" : "eq7.3") << ','
      << (parameters.filling_height > 0.0 ? number_string(parameters.filling_height, 10) : "nan")
      << ',' << number_string(f, 10) << ',' << number_string(m.R_c, 10) << ','
      << number_string(result.R_c_error, 10) << ',' << number_string(result.W, 10) << ','
      << number_string(result.W_error, 10) << ',' << number_string(m.slip, 10) << ','
      << number_string(result.slip_error, 10) << ',' << number_string(f_e, 10) << ','
      << number_string(f_e_error, 10) << ',' << number_string(result.centre.centre[0], 10) << ','
      << number_string(result.centre.standard_error[0], 10) << ','
      << number_string(result.centre.centre[1], 10) << ','
      << number_string(result.centre.standard_error[1], 10) << ',' << result.n_tracks << ','
      << result.n_samples << ',' << result.fit.n_points << ','
      << number_string(result.fit.reduced_chi2, 10) << ',' << number_string(result.fit.rms, 10)
      << '\n';
  return out.str();
}



void write_results(const RunDirectory  &directory,
                   const PtvResult     &result,
                   const PtvParameters &parameters)
{
  directory.write("surface_band.csv", surface_band_csv(result, parameters));

  {
    std::ostringstream out;
    out << "# units: r [m]; omega, omega_err, omega_fit [-] (u_theta / (2 pi r f)); n_samples "
           "[-]\n"
        << "r,omega,omega_err,n_samples,omega_fit\n";
    for (std::size_t i = 0; i < result.profile.r.size(); ++i)
      out << number_string(result.profile.r[i], 10) << ','
          << number_string(result.profile.omega[i], 10) << ','
          << number_string(result.profile.error[i], 10) << ',' << result.profile.n_samples[i] << ','
          << number_string(result.fit.model(result.profile.r[i]), 10) << '\n';
    directory.write("omega_profile.csv", out.str());
  }

  {
    // Coarse-grained field, nodes with data only (zero density = no tracer nearby).
    std::ostringstream out;
    out << "# units: x, y, r [m]; density [-] (kernel-weighted tracer count); u_x, u_y, u_theta "
           "[m/s]; omega [-] (u_theta / (2 pi r f))\n"
        << "x,y,density,u_x,u_y,r,u_theta,omega\n";
    const auto &g = result.grid;
    for (std::size_t j = 0; j < g.ny; ++j)
      for (std::size_t i = 0; i < g.nx; ++i)
      {
        const auto k = j * g.nx + i;
        if (!(g.density[k] > 0.0))
          continue;
        const Vec2   x  = g.node(i, j);
        const Vec2  &v  = g.velocity[k];
        const double dx = x[0] - result.centre.centre[0], dy = x[1] - result.centre.centre[1];
        const double r  = std::hypot(dx, dy);
        const double ut = r > 0.0 ? result.sense * (-dy * v[0] + dx * v[1]) / r : 0.0;
        out << number_string(x[0], 10) << ',' << number_string(x[1], 10) << ','
            << number_string(g.density[k], 10) << ',' << number_string(v[0], 10) << ','
            << number_string(v[1], 10) << ',' << number_string(r, 10) << ','
            << number_string(ut, 10) << ','
            << number_string(r > 0.0 ? ut / (2.0 * M_PI * r * parameters.rotation_frequency) : 0.0,
                             10)
            << '\n';
      }
    directory.write("surface_velocity.csv", out.str());
  }

  const auto    &m = result.fit.model;
  nlohmann::json j;
  j["source"]             = parameters.source_label;
  j["model"]              = result.fit.slip_fitted ? "Eq. 7.6 (erf with slip)" : "Eq. 7.3 (erf)";
  j["n_detections"]       = result.n_detections;
  j["n_frames"]           = result.n_frames;
  j["n_tracks"]           = result.n_tracks;
  j["mean_track_length"]  = result.mean_track_length;
  j["n_velocity_samples"] = result.n_samples;
  j["centre"]             = {{"fitted", parameters.fit_centre},
                             {"x_m", result.centre.centre[0]},
                             {"y_m", result.centre.centre[1]},
                             {"x_m_error", result.centre.standard_error[0]},
                             {"y_m_error", result.centre.standard_error[1]},
                             {"x_px", result.centre_px[0]},
                             {"y_px", result.centre_px[1]},
                             {"x_px_error", result.centre_px_error[0]},
                             {"y_px_error", result.centre_px_error[1]},
                             {"chords", result.centre.n_samples}};
  j["rotation_sense"]     = result.sense > 0 ? "counterclockwise" : "clockwise";
  j["fit"]                = {{"f", parameters.rotation_frequency},
                             {"f_over_f_e", m.amplitude},
                             {"f_over_f_e_error", result.amplitude_error},
                             {"R_c", m.R_c},
                             {"R_c_error", result.R_c_error},
                             {"W", result.W},
                             {"W_error", result.W_error},
                             {"W_fitted", m.W},
                             {"slip", m.slip},
                             {"slip_error", result.slip_error},
                             {"errors_from_fit",
                              {{"f_over_f_e", result.fit.amplitude_error},
                               {"R_c", result.fit.R_c_error},
                               {"W_fitted", result.fit.W_error},
                               {"slip", result.fit.slip_error}}},
                             {"errors_from_centre",
                              {{"f_over_f_e", result.amplitude_error_centre},
                               {"R_c", result.R_c_error_centre},
                               {"W", result.W_error_centre},
                               {"slip", result.slip_error_centre}}},
                             {"reduced_chi2", result.fit.reduced_chi2},
                             {"rms", result.fit.rms},
                             {"profile_points", result.fit.n_points},
                             {"iterations", result.fit.iterations},
                             {"profile_source", parameters.profile_from_grid ? "grid" : "tracers"}};
  add_build_info(j);
  directory.write("summary.json", j.dump(2) + "\n");
}
} // namespace granflow::ptv
