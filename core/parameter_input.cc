#include "parameter_input.h"

#include "input_error.h"
#include "parameter_path.h"

#include <deal.II/base/exceptions.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

namespace granflow
{
std::vector<std::string> split_parameter_path(const std::string &path)
{
  std::vector<std::string> parts;
  std::size_t              begin = 0;
  for (std::size_t slash; (slash = path.find('/', begin)) != std::string::npos; begin = slash + 1)
    parts.push_back(path.substr(begin, slash - begin));
  parts.push_back(path.substr(begin));
  return parts;
}



namespace
{
// deal.II exceptions carry a long banner; users need only the sentence that says what is wrong.
std::string exception_text(const dealii::ExceptionBase &e)
{
  std::ostringstream info;
  e.print_info(info);
  std::string text = info.str();
  // Collapse the layout of deal.II's messages to one paragraph.
  text = std::regex_replace(text, std::regex("\\s+"), " ");
  text = std::regex_replace(text, std::regex("^ +| +$"), "");
  return text;
}



void print_json_tree(const nlohmann::json &tree, std::ostream &out, const std::string &indent)
{
  // Entries first, then subsections: deal.II's ordering convention for `.prm` files.
  for (auto it = tree.begin(); it != tree.end(); ++it)
  {
    const auto &node = it.value();
    if (!(node.is_object() && node.contains("value")))
      continue;
    const std::string name          = it.key();
    const std::string documentation = node.value("documentation", "");
    const std::string pattern       = node.value("pattern_description", "");
    const std::string default_value = node.value("default_value", "");
    // Wrap the help text to keep the listing readable in a terminal.
    std::istringstream doc(documentation);
    std::string        word, line;
    while (doc >> word)
    {
      if (!line.empty() && indent.size() + line.size() + word.size() > 95)
      {
        out << indent << "# " << line << "\n";
        line.clear();
      }
      line += (line.empty() ? "" : " ") + word;
    }
    if (!line.empty())
      out << indent << "# " << line << "\n";
    out << indent << "# Default: " << default_value << "\n";
    out << indent << "# Allowed: " << pattern << "\n";
    out << indent << "set " << name << " = " << node.value("value", "") << "\n\n";
  }
  for (auto it = tree.begin(); it != tree.end(); ++it)
  {
    const auto &node = it.value();
    if (!node.is_object() || node.contains("value"))
      continue;
    out << indent << "subsection " << it.key() << "\n";
    print_json_tree(node, out, indent + "  ");
    out << indent << "end\n\n";
  }
}

// Expand `include FILE` lines with FILE relative to the including file (deal.II would resolve
// them against the working directory), so parameter files can build on each other wherever the
// run starts from.
std::string expand_includes(const std::filesystem::path &file, const int depth)
{
  if (depth > 16)
    throw InputError("Parameter file '" + file.string() +
                     "': 'include' nested more than 16 deep (an include cycle?).");
  std::ifstream in(file);
  if (!in)
    throw InputError("Cannot open parameter file '" + file.string() + "'.");
  std::ostringstream out;
  std::string        line;
  const std::regex   include_line("^\\s*include\\s+(.*\\S)\\s*$");
  while (std::getline(in, line))
  {
    std::smatch       match;
    const std::string code = line.substr(0, line.find('#'));
    if (std::regex_match(code, match, include_line))
    {
      std::filesystem::path target = match[1].str();
      if (target.is_relative())
        target = file.parent_path() / target;
      out << expand_includes(target, depth + 1) << "\n";
    }
    else
      out << line << "\n";
  }
  return out.str();
}
} // namespace



void apply_override(dealii::ParameterHandler &prm, const std::string &assignment)
{
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set '" + assignment +
                     "': expected \"Section/Subsection/Name=value\" (an '=' after the name).");
  auto trim = [](std::string s)
  {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  const std::string        path  = trim(assignment.substr(0, eq));
  const std::string        value = trim(assignment.substr(eq + 1));
  std::vector<std::string> parts = split_parameter_path(path);
  for (auto &p : parts)
    p = trim(p);
  const std::string name = parts.back();
  parts.pop_back();

  // Check the path exists before entering: enter_subsection() would silently create it.
  std::ostringstream json;
  prm.print_parameters(json, dealii::ParameterHandler::OutputStyle::JSON);
  nlohmann::json        tree = nlohmann::json::parse(json.str());
  const nlohmann::json *node = &tree;
  for (const auto &section : parts)
  {
    const std::string &key = section;
    if (!node->contains(key) || (*node)[key].contains("value"))
      throw InputError("--set '" + assignment + "': unknown subsection '" + section +
                       "' in parameter path '" + path +
                       "'. Run with --print-parameters to list all parameters.");
    node = &(*node)[key];
  }
  const std::string &key = name;
  if (!node->contains(key) || !(*node)[key].contains("value"))
    throw InputError("--set '" + assignment + "': unknown parameter '" + path +
                     "'. Run with --print-parameters to list all parameters.");
  const std::string pattern = (*node)[key].value("pattern_description", "");

  for (const auto &section : parts)
    prm.enter_subsection(section);
  try
  {
    prm.set(name, value);
  }
  catch (const dealii::ExceptionBase &)
  {
    for (std::size_t i = 0; i < parts.size(); ++i)
      prm.leave_subsection();
    throw InputError("Invalid value '" + value + "' for parameter '" + path +
                     "' (from --set). Allowed: " + pattern);
  }
  for (std::size_t i = 0; i < parts.size(); ++i)
    prm.leave_subsection();
}



void read_parameters(dealii::ParameterHandler &prm, const ParameterInput &input)
{
  if (!input.parameter_file.empty())
  {
    const std::string text = expand_includes(input.parameter_file, 0);
    try
    {
      prm.parse_input_from_string(text, "", /*skip_undefined=*/false);
    }
    catch (const dealii::ExceptionBase &e)
    {
      throw InputError("Parameter file '" + input.parameter_file + "': " + exception_text(e));
    }
  }
  for (const auto &assignment : input.overrides)
    apply_override(prm, assignment);
}



void print_documented_parameters(const dealii::ParameterHandler &prm, std::ostream &out)
{
  std::ostringstream json;
  prm.print_parameters(json, dealii::ParameterHandler::OutputStyle::JSON);
  const nlohmann::json tree = nlohmann::json::parse(json.str());
  out << "# granflow parameters: every entry with its help text, default and allowed values.\n"
      << "# This output is itself a valid parameter file.\n\n";
  print_json_tree(tree, out, "");
}



std::string parameters_as_prm(const dealii::ParameterHandler &prm)
{
  std::ostringstream out;
  prm.print_parameters(out, dealii::ParameterHandler::OutputStyle::ShortPRM);
  return out.str();
}
} // namespace granflow
