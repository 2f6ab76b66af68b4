// `granflow compare`: continuum shear band vs DEM (and experiment), CSV + JSON + plot.
#include "app/commands.h"

#include "core/build_info.h"
#include "core/input_error.h"
#include "core/run_directory.h"
#include "dem_calibration/compare/band_comparison.h"

#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace granflow::app
{
namespace
{
struct CompareOptions
{
  std::string continuum_dir, dem_dir, experiment_file, output_dir, dem_run_dir;
  double      dem_torque_start = -1.0;
  bool        plot             = true;
};



std::string find_band_table(const std::string              &directory,
                            const std::vector<std::string> &names,
                            const std::string              &option)
{
  for (const auto &name : names)
  {
    const auto path = std::filesystem::path(directory) / name;
    if (std::filesystem::exists(path))
      return path.string();
  }
  throw InputError(option + " '" + directory + "': no " + names.front() +
                   " in it (is it the output directory of the right command?).");
}



// The plot is a convenience: CSV and JSON are the results; a missing Python only notes it.
void make_plot(const CompareOptions &o, const RunDirectory &out)
{
  std::vector<std::string> arguments = {"--out", out.path(), "--continuum", o.continuum_dir};
  if (!o.dem_dir.empty())
  {
    arguments.push_back("--dem");
    arguments.push_back(o.dem_dir);
  }
  run_plot_script("granflow compare",
                  "plot_comparison.py",
                  arguments,
                  "comparison.png",
                  "comparison.csv and comparison.json are complete.");
}



void run_compare(const CompareOptions &o)
{
  if (o.dem_dir.empty() && o.experiment_file.empty())
    throw InputError("give --dem DIR and/or --experiment FILE to compare the continuum run with.");
  const auto continuum =
      compare::BandTable::read(find_band_table(o.continuum_dir, {"shear_band.csv"}, "--continuum"));
  std::optional<compare::BandTable> dem;
  if (!o.dem_dir.empty())
    dem = compare::BandTable::read(
        find_band_table(o.dem_dir, {"dem_shear_band.csv", "shear_band.csv"}, "--dem"));
  std::vector<compare::SurfaceBand> experiment;
  if (!o.experiment_file.empty())
    experiment = compare::read_surface_bands(o.experiment_file, continuum.z_max());

  const auto torque_continuum = compare::read_torque(o.continuum_dir);
  auto       torque_dem       = o.dem_dir.empty() ? std::nullopt : compare::read_torque(o.dem_dir);
  std::optional<compare::DemTorque> dem_torque;
  if (!o.dem_run_dir.empty())
  {
    dem_torque = compare::read_dem_torque(o.dem_run_dir, o.dem_torque_start);
    torque_dem = dem_torque->torque_Nm;
  }
  auto result = compare::compare_bands(continuum, dem, experiment, torque_continuum, torque_dem);
  if (dem_torque)
    result.summary["dem_torque"] = {{"run_directory", o.dem_run_dir},
                                    {"shear_time_start_s", dem_torque->start_s},
                                    {"shear_time_end_s", dem_torque->end_s},
                                    {"rows", dem_torque->n_rows}};
  result.summary["continuum_directory"] = o.continuum_dir;
  result.summary["dem_directory"]       = o.dem_dir;
  result.summary["experiment_file"]     = o.experiment_file;
  add_build_info(result.summary);

  const RunDirectory out(o.output_dir);
  out.write("comparison.csv",
            result.table.to_string(
                {"granflow compare: continuum vs DEM shear band",
                 "units: z, R_c_continuum, W_continuum, R_c_dem, W_dem, R_c_error_dem, "
                 "W_error_dem, dR_c, dW [m]; W_relative_error [-]",
                 "dR_c = R_c_continuum - R_c_dem, dW = W_continuum - W_dem"}));
  out.write("comparison.json", result.summary.dump(2) + "\n");
  std::cout << "compare: " << result.table.n_rows() << " heights";
  if (dem)
    std::cout << ", max |dR_c| = " << result.summary["max_abs_dR_c_m"].get<double>() * 1e3
              << " mm, rms |dR_c| = " << result.summary["rms_dR_c_m"].get<double>() * 1e3
              << " mm, mean relative width error = "
              << result.summary["mean_relative_width_error"].get<double>();
  std::cout << "\n";
  if (o.plot)
    make_plot(o, out);
}
} // namespace



void add_compare_command(CLI::App &app)
{
  auto *command = app.add_subcommand(
      "compare",
      "Compare a continuum shear band (granflow solve output) with DEM (granflow "
      "calibrate output) and/or an experiment; writes comparison.csv, comparison.json "
      "and comparison.png.");
  auto o = std::make_shared<CompareOptions>();
  command->add_option("--continuum", o->continuum_dir, "Output directory of granflow solve")
      ->required();
  command->add_option(
      "--dem", o->dem_dir, "Output directory of granflow calibrate (dem_shear_band.csv)");
  command->add_option("--experiment",
                      o->experiment_file,
                      "Surface band CSV: granflow ptv surface_band.csv (R_c,W in m) or a table "
                      "with H_mm,R_c_mm,W_mm columns");
  command->add_option("--dem-run",
                      o->dem_run_dir,
                      "Output directory of granflow dem: the DEM torque is the mean "
                      "|torque_rotating_full_cell| of its torque.csv (instead of a "
                      "torque_rotating_Nm in the --dem directory)");
  command->add_option("--dem-torque-start",
                      o->dem_torque_start,
                      "Shear time from which --dem-run's torque is averaged [s] (default: the "
                      "second half of the shear)");
  command->add_option("--out", o->output_dir, "Output directory")->required();
  command->add_flag("!--no-plot", o->plot, "Do not call the plotting script");
  command->callback([o]() { run_compare(*o); });
}
} // namespace granflow::app
