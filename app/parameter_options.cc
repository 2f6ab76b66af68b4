#include "app/commands.h"

#include "core/input_error.h"
#include "core/parameter_input.h"

#include <deal.II/base/parameter_handler.h>

#include <iostream>

namespace granflow::app
{
std::shared_ptr<ParameterOptions> add_parameter_options(CLI::App &command, const bool file_required)
{
  auto options           = std::make_shared<ParameterOptions>();
  options->file_required = file_required;
  // Not marked required for CLI11: --print-parameters works without a file.
  command.add_option("file",
                     options->input.parameter_file,
                     file_required ? "Parameter file (deal.II .prm format)"
                                   : "Parameter file (deal.II .prm format), optional");
  command
      .add_option("--set",
                  options->input.overrides,
                  "Override an entry after the file is read: \"Section/Sub/Name=value\" "
                  "(repeatable)")
      ->expected(1)
      ->take_all();
  command.add_flag("--print-parameters",
                   options->print_parameters,
                   "Print every parameter with its default, allowed values and help, then exit");
  return options;
}



ParameterCommand add_parameter_command(CLI::App          &app,
                                       const std::string &name,
                                       const std::string &description,
                                       const bool         file_required)
{
  auto *command = app.add_subcommand(name, description);
  return {command, add_parameter_options(*command, file_required)};
}



bool prepare_parameters(const ParameterOptions                                &options,
                        dealii::ParameterHandler                              &prm,
                        const std::function<void(dealii::ParameterHandler &)> &declare,
                        const std::vector<PathEntry>                          &input_paths)
{
  declare(prm);
  if (options.print_parameters)
  {
    read_parameters(prm, options.input);
    print_documented_parameters(prm, std::cout);
    return false;
  }
  if (options.file_required && options.input.parameter_file.empty())
    throw InputError("a parameter file is required (granflow <command> FILE.prm); "
                     "see --print-parameters for all entries.");
  read_parameters(prm, options.input);
  resolve_input_paths(prm, options.input, input_paths);
  return true;
}
} // namespace granflow::app
