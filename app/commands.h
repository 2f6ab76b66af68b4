#pragma once

#include "core/input_paths.h"
#include "core/parameter_input.h"

#include <deal.II/base/parameter_handler.h>

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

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



/** @brief A subcommand with its parameter options (add_parameter_options). */
struct ParameterCommand
{
  CLI::App                         *command;
  std::shared_ptr<ParameterOptions> options;
};

/**
 * @brief Add the subcommand @p name with @p description and its parameter options (FILE.prm,
 * --set, --print-parameters); the caller adds the command's own options and its callback.
 */
ParameterCommand add_parameter_command(CLI::App          &app,
                                       const std::string &name,
                                       const std::string &description,
                                       bool               file_required = true);



/**
 * @brief prepare_parameters, then Parameters::parse_parameters: the parsed parameters, or
 * nothing when --print-parameters printed them. @p declare defaults to
 * Parameters::declare_parameters.
 */
template <class Parameters>
std::optional<Parameters> read_command_parameters(
    const ParameterOptions                                &options,
    dealii::ParameterHandler                              &prm,
    const std::vector<PathEntry>                          &input_paths = {},
    const std::function<void(dealii::ParameterHandler &)> &declare = Parameters::declare_parameters)
{
  if (!prepare_parameters(options, prm, declare, input_paths))
    return std::nullopt;
  std::optional<Parameters> parameters(std::in_place);
  parameters->parse_parameters(prm);
  return parameters;
}



/**
 * @brief A subcommand that reads its Parameters from the parameter file and then calls
 * @p run(parameters, options, prm); --print-parameters prints them instead. The relative input
 * paths of @p input_paths are resolved as prepare_parameters says. Returns the subcommand for
 * further options.
 */
template <class Parameters>
CLI::App *add_parameter_command(
    CLI::App                     &app,
    const std::string            &name,
    const std::string            &description,
    const std::vector<PathEntry> &input_paths,
    std::function<void(const Parameters &, const ParameterOptions &, dealii::ParameterHandler &)>
        run)
{
  const auto sub = add_parameter_command(app, name, description);
  sub.command->callback(
      [options = sub.options, input_paths, run]()
      {
        dealii::ParameterHandler prm;
        if (const auto parameters = read_command_parameters<Parameters>(*options, prm, input_paths))
          run(*parameters, *options, prm);
      });
  return sub.command;
}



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
