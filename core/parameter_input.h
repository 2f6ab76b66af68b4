#pragma once

#include <deal.II/base/parameter_handler.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace granflow
{
/**
 * @brief What a user gave on the command line to configure a run: an optional parameter file
 * and `--set "Section/Sub/Name=value"` overrides applied after it, in order.
 */
struct ParameterInput
{
  /** @brief Path of the `.prm` file; empty means defaults only. */
  std::string parameter_file;
  /** @brief Overrides "Section/Sub/Name=value", applied after the file. */
  std::vector<std::string> overrides;
};



/**
 * @brief Fill @p prm (already declared) from @p input: parse the file, then apply the overrides.
 *
 * Every problem (missing file, unknown subsection or entry, value that does not match its
 * pattern) is rethrown as granflow::InputError with a message naming the entry, the value and
 * the allowed range.
 */
void read_parameters(dealii::ParameterHandler &prm, const ParameterInput &input);



/**
 * @brief Apply one override "Section/Sub/Name=value" to @p prm.
 * @throws InputError naming the entry if it is undeclared or the value is out of range.
 */
void apply_override(dealii::ParameterHandler &prm, const std::string &assignment);



/**
 * @brief Print every declared parameter as a valid `.prm` file: each entry preceded by its help
 * text (with units), its default value and its allowed values.
 */
void print_documented_parameters(const dealii::ParameterHandler &prm, std::ostream &out);



/**
 * @brief The parameters as they are now (defaults included), as a `.prm` text; written to
 * `parameters.prm` of each run.
 */
std::string parameters_as_prm(const dealii::ParameterHandler &prm);
} // namespace granflow
