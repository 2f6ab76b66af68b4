#pragma once

#include "core/input_paths.h"
#include "core/parameter_input.h"

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>

namespace dealii
{
class ParameterHandler;
}

namespace granflow::app
{
/**
 * @brief Options every parameter-driven subcommand shares: the `.prm` file (positional),
 * repeatable `--set "Section/Sub/Name=value"` and `--print-parameters`.
 */
struct ParameterOptions
{
  ParameterInput input;
  bool           print_parameters = false;
  bool           file_required    = false;
};



/**
 * @brief Add FILE.prm, --set and --print-parameters to @p command; the returned options are
 * filled when the command line is parsed.
 */
std::shared_ptr<ParameterOptions> add_parameter_options(CLI::App &command, bool file_required);



/**
 * @brief The common flow of a parameter-driven command: declare, then either print all
 * parameters (and return false) or read file + overrides, make the relative input paths of
 * @p input_paths absolute by the rule of core/input_paths.h (relative to the parameter file;
 * to the working directory when given with --set), and return true.
 * Input errors are thrown as granflow::InputError.
 */
bool prepare_parameters(const ParameterOptions                                &options,
                        dealii::ParameterHandler                              &prm,
                        const std::function<void(dealii::ParameterHandler &)> &declare,
                        const std::vector<PathEntry>                          &input_paths = {});



/** @brief `granflow rheology` (rheology_command.cc). */
void add_rheology_command(CLI::App &app);

/** @brief `granflow compare` (compare_command.cc). */
void add_compare_command(CLI::App &app);

/** @brief Continuum commands: solve, refine, ... (solver_commands.cc). */
void add_solver_commands(CLI::App &app);

/** @brief Everything `granflow solve` reads (solver_commands.cc; with the nonlocal solver when
 *  it is built). */
void declare_solve_parameters(dealii::ParameterHandler &prm);
/** @brief The input paths of the solve parameters (Mesh/File), resolved by prepare_parameters. */
const std::vector<PathEntry> &solve_input_paths();

/** @brief `granflow sweep` (sweep_command.cc; needs the solver). */
void add_sweep_command(CLI::App &app);

/** @brief `granflow study` (study_command.cc; needs the solver, the DEM and the calibration). */
void add_study_command(CLI::App &app);

/** @brief `granflow migrate` (migrate_command.cc; continuum liquid migration). */
void add_migrate_command(CLI::App &app);

/** @brief DEM commands: dem (dem_commands.cc). */
void add_dem_commands(CLI::App &app);

/** @brief Coarse-graining and calibration commands: cg, calibrate (calibration_commands.cc). */
void add_calibration_commands(CLI::App &app);

/** @brief Particle-tracking velocimetry: ptv (ptv_commands.cc). */
void add_ptv_commands(CLI::App &app);
} // namespace granflow::app
