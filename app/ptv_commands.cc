// `granflow ptv FILE.prm`: tracer detections -> surface velocity -> surface shear band (Ch. 7).
#include "app/commands.h"

#include "core/atomic_file.h"
#include "core/input_error.h"
#include "core/run_directory.h"
#include "dem_calibration/ptv/analysis.h"
#include "dem_calibration/ptv/parameters.h"
#include "dem_calibration/ptv/synthetic.h"

#include <deal.II/base/parameter_handler.h>

#include <iomanip>
#include <iostream>
#include <sstream>

namespace granflow::app
{
namespace
{
void generate_synthetic(const ptv::PtvParameters &parameters, const std::string &output)
{
  const auto        &s    = parameters.synthetic;
  const auto         data = ptv::generate_synthetic_detections(s);
  std::ostringstream t;
  t << std::setprecision(10);
  t << "synthetic tracer detections (granflow ptv --generate-synthetic), Eq. 7.6 truth:";
  std::vector<std::string> comment{t.str()};
  auto                     line = [&](const std::string &name, double value)
  {
    std::ostringstream l;
    l << std::setprecision(10) << "true " << name << " = " << value;
    comment.push_back(l.str());
  };
  line("f_over_f_e", s.band.amplitude);
  line("R_c [m]", s.band.R_c);
  line("W [m]", s.band.W);
  line("slip", s.band.slip);
  line("centre_x [px]", s.centre_px[0]);
  line("centre_y [px]", s.centre_px[1]);
  line("f [rev/s]", s.rotation_frequency);
  line("frame_rate [1/s]", s.frame_rate);
  line("pixel_size [m/px]", s.pixel_size);
  line("position_noise [px]", s.position_noise);
  line("miss_probability", s.miss_probability);
  line("seed", static_cast<double>(s.seed));
  write_file_atomically(output, ptv::detections_to_csv(data.detections, comment));
  std::cout << "wrote " << data.detections.size() << " detections of " << s.n_frames
            << " frames to " << output << "\n";
}



void run_ptv(const ParameterOptions &options, const std::string &synthetic_output)
{
  dealii::ParameterHandler prm;
  const auto               read = read_command_parameters<ptv::PtvParameters>(
      options, prm, {{"Input/Detections file", PathKind::input}});
  if (!read)
    return;
  const ptv::PtvParameters &parameters = *read;

  if (!synthetic_output.empty())
  {
    generate_synthetic(parameters, synthetic_output);
    return;
  }

  const auto detections = ptv::read_detections_csv(parameters.detections_file);
  const auto result     = ptv::analyse_detections(detections, parameters);

  RunDirectory directory(parameters.output_directory);
  directory.record_parameters(options.input, prm);
  ptv::write_results(directory, result, parameters);

  const auto &m = result.fit.model;
  std::cout << std::setprecision(6) << "ptv: " << result.n_detections << " detections in "
            << result.n_frames << " frames, " << result.n_tracks << " tracks (mean "
            << result.mean_track_length << " frames), " << result.n_samples << " velocity samples\n"
            << "centre of rotation (Eq. 7.2): x = " << result.centre_px[0] << " +- "
            << result.centre_px_error[0] << " px, y = " << result.centre_px[1] << " +- "
            << result.centre_px_error[1] << " px\n"
            << (result.fit.slip_fitted ? "Eq. 7.6" : "Eq. 7.3") << " fit to " << result.fit.n_points
            << " bins: R_c = " << m.R_c << " +- " << result.R_c_error << " m, W = " << result.W
            << " +- " << result.W_error << " m, slip = " << m.slip << " +- " << result.slip_error
            << ", f/f_e = " << m.amplitude << " +- " << result.amplitude_error
            << ", reduced chi2 = " << result.fit.reduced_chi2 << "\n"
            << "wrote " << directory.file("surface_band.csv") << "\n";
}
} // namespace



void add_ptv_commands(CLI::App &app)
{
  const auto ptv = add_parameter_command(
      app,
      "ptv",
      "Particle-tracking velocimetry of the free surface: link tracer detections (CSV frame,x,y "
      "in pixels) into tracks, fit the centre of rotation (Eq. 7.2), coarse-grain the "
      "velocities, and fit the surface shear band omega(r) (Eq. 7.3 / 7.6). Writes "
      "surface_band.csv, omega_profile.csv, surface_velocity.csv, summary.json.");
  auto synthetic = std::make_shared<std::string>();
  ptv.command->add_option("--generate-synthetic",
                          *synthetic,
                          "Instead of analysing, write synthetic detections (subsection "
                          "'Synthetic' of the parameters) to this CSV file");
  ptv.command->callback([options = ptv.options, synthetic]() { run_ptv(*options, *synthetic); });
}
} // namespace granflow::app
