// `granflow sweep`: one `granflow solve` per value of one parameter, each in its own folder, as
// a child process so a failed point (non-convergence, crash) is recorded and the sweep goes on.
#include "app/commands.h"

#include "core/build_info.h"
#include "core/child_process.h"
#include "core/csv_table.h"
#include "core/input_error.h"
#include "core/progress.h"
#include "core/run_directory.h"
#include "solver/solver_parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace granflow::app
{
namespace
{
struct SweepOptions
{
  std::string              parameter;
  std::vector<std::string> values;
  std::string              output_dir = "output/sweep";
};



std::string folder_name(const std::string &parameter, const std::string &value, std::size_t k)
{
  // "Geometry/Filling height" = 0.013 -> "03_Filling_height_0.013": sortable and readable.
  std::string name = parameter.substr(parameter.find_last_of('/') + 1) + "_" + value;
  for (auto &c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_'))
      c = '_';
  std::ostringstream s;
  s.width(2);
  s.fill('0');
  s << k << "_" << name;
  return s.str();
}



// Run `granflow solve` in a child process; stdout and stderr go to log_file. Returns the exit code.
int run_solve(const std::string              &parameter_file,
              const std::vector<std::string> &overrides,
              const std::string              &log_file)
{
  return run_solve_process("sweep", "/proc/self/exe", parameter_file, overrides, log_file);
}



void run_sweep(const ParameterOptions &options, const SweepOptions &sweep)
{
  if (options.print_parameters)
  {
    dealii::ParameterHandler prm;
    prepare_parameters(options, prm, declare_solve_parameters);
    return;
  }
  if (sweep.values.empty())
    throw InputError("--values: give at least one value (comma separated).");

  // Validate every case before the first solve: a typo must not cost a sweep.
  for (const auto &value : sweep.values)
  {
    dealii::ParameterHandler prm;
    declare_solve_parameters(prm);
    read_parameters(prm, options.input);
    apply_override(prm, sweep.parameter + "=" + value);
    solver::SolverParameters p;
    p.parse_parameters(prm);
  }

  const RunDirectory       out(sweep.output_dir);
  CsvTable                 table({"value",
                                  "converged",
                                  "exit_code",
                                  "R_c_surface",
                                  "W_surface",
                                  "R_c_half",
                                  "W_half",
                                  "torque_rotating_Nm",
                                  "newton_iterations",
                                  "wall_time_s"});
  std::vector<std::string> folders;
  const double             nan   = std::numeric_limits<double>::quiet_NaN();
  const auto               start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < sweep.values.size(); ++k)
  {
    const std::string &value  = sweep.values[k];
    const std::string  folder = folder_name(sweep.parameter, value, k);
    folders.push_back(folder);
    const std::string        case_dir  = out.file(folder);
    std::vector<std::string> overrides = options.input.overrides;
    overrides.push_back(sweep.parameter + "=" + value);
    overrides.push_back("Output/Directory=" + case_dir);
    std::cout << "sweep [" << k + 1 << "/" << sweep.values.size() << "] " << sweep.parameter
              << " = " << value << " ... " << std::flush;
    std::filesystem::create_directories(case_dir);
    const int code = run_solve(options.input.parameter_file, overrides, case_dir + "/solve.log");

    double R_s = nan, W_s = nan, R_h = nan, W_h = nan, torque = nan, newton = nan, wall = nan;
    bool   converged = false;
    if (code == 0)
      try
      {
        std::ifstream  in(case_dir + "/summary.json");
        nlohmann::json summary = nlohmann::json::parse(in);
        converged              = summary.value("converged", false);
        torque                 = summary.value("torque_rotating_Nm", nan);
        newton                 = summary.value("newton_iterations", nan);
        wall                   = summary.value("wall_time_s", nan);
        // NaN where the solve found no band (summary null, shear_band.csv `reason`).
        const auto number = [&](const char *key) {
          return summary.contains(key) && summary[key].is_number() ? summary[key].get<double>()
                                                                   : nan;
        };
        R_s = number("R_c_surface_m");
        W_s = number("W_surface_m");
        R_h = number("R_c_mid_height_m");
        W_h = number("W_mid_height_m");
        if (!summary.contains("R_c_surface_m")) // planar cell: x_c
        {
          R_s = number("x_c_surface_m");
          R_h = number("x_c_mid_height_m");
        }
      }
      catch (const std::exception &e)
      {
        converged = false;
        std::cout << "(unreadable results: " << e.what() << ") ";
      }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t left = sweep.values.size() - k - 1;
    std::cout << (converged ? "converged"
                            : "FAILED (exit code " + std::to_string(code) + ", see " + folder +
                                  "/solve.log)")
              << " | elapsed " << format_duration(elapsed);
    if (left > 0)
      std::cout << " | ETA " << format_duration(elapsed / (k + 1) * left);
    std::cout << std::endl;
    double numeric_value = nan;
    try
    {
      numeric_value = std::stod(value);
    }
    catch (const std::exception &)
    {
    }
    table.add_row({numeric_value,
                   converged ? 1.0 : 0.0,
                   double(code),
                   R_s,
                   W_s,
                   R_h,
                   W_h,
                   torque,
                   newton,
                   wall});
    // Rewritten after every point: an interrupted sweep keeps what it has.
    std::vector<std::string> comments = {
        "granflow sweep over '" + sweep.parameter + "' (" + version_string() + ")",
        "units: value [unit of the parameter]; converged [-] (1 or 0); exit_code [-]; "
        "R_c_surface, W_surface, R_c_half, W_half [m] (nan: no band); torque_rotating_Nm [N m] "
        "(full cell); newton_iterations [-]; wall_time_s [s]"};
    for (std::size_t i = 0; i < folders.size(); ++i)
      comments.push_back("row " + std::to_string(i + 1) + ": " + folders[i]);
    out.write("sweep.csv", table.to_string(comments));
  }
  std::error_code ec;
  std::filesystem::remove(out.file("sweep.png"), ec); // not the picture of an earlier sweep
  run_plot_script("granflow sweep",
                  "plot_sweep.py",
                  {out.path()},
                  "sweep.png",
                  "sweep.csv and the runs are complete.");
}
} // namespace



void add_sweep_command(CLI::App &app)
{
  const auto [command, options] = add_parameter_command(
      app,
      "sweep",
      "One granflow solve per value of one parameter (each in its own folder); "
      "writes sweep.csv with surface and mid-height band, torque, iterations, time. "
      "A failed point is recorded and the sweep goes on.");
  auto sweep = std::make_shared<SweepOptions>();
  command
      ->add_option("--param",
                   sweep->parameter,
                   "Parameter to vary, as \"Section/Sub/Name\" (e.g. \"Geometry/Filling height\")")
      ->required();
  command->add_option("--values", sweep->values, "Values, comma separated")
      ->delimiter(',')
      ->required();
  command->add_option("--out", sweep->output_dir, "Output directory (default output/sweep)");
  command->callback([options = options, sweep]() { run_sweep(*options, *sweep); });
}
} // namespace granflow::app
