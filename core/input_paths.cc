#include "core/input_paths.h"

#include "core/input_error.h"
#include "core/parameter_helpers.h"
#include "core/parameter_path.h"

#include <filesystem>

namespace granflow
{
namespace
{
std::string trimmed(const std::string &s)
{
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}



// The last --set of this entry wins, as in read_parameters().
bool set_on_command_line(const ParameterInput &input, const std::string &entry)
{
  for (const auto &assignment : input.overrides)
  {
    const auto eq = assignment.find('=');
    if (eq != std::string::npos && trimmed(assignment.substr(0, eq)) == entry)
      return true;
  }
  return false;
}



template <typename Action>
void at_entry(dealii::ParameterHandler &prm, const std::string &entry, const Action &action)
{
  const auto parts = split_parameter_path(entry);
  for (std::size_t k = 0; k + 1 < parts.size(); ++k)
    prm.enter_subsection(parts[k]);
  action(parts.back());
  for (std::size_t k = 0; k + 1 < parts.size(); ++k)
    prm.leave_subsection();
}
} // namespace



std::string absolute_against(const std::string &path, const std::string &base)
{
  if (path.empty() || std::filesystem::path(path).is_absolute())
    return path;
  return (std::filesystem::absolute(base) / path).lexically_normal().string();
}



void resolve_input_paths(dealii::ParameterHandler     &prm,
                         const ParameterInput         &input,
                         const std::vector<PathEntry> &entries)
{
  const std::string file_folder =
      input.parameter_file.empty()
          ? std::string(".")
          : std::filesystem::path(input.parameter_file).parent_path().string();
  for (const auto &[entry, kind] : entries)
  {
    const std::string base =
        set_on_command_line(input, entry) || file_folder.empty() ? "." : file_folder;
    at_entry(prm,
             entry,
             [&](const std::string &name)
             {
               const std::string value = prm.get(name);
               std::string       resolved;
               if (kind == PathKind::input)
                 resolved = absolute_against(trimmed(value), base);
               else
                 for (const auto &item : split_list(value))
                   resolved += (resolved.empty() ? "" : ",") + absolute_against(item, base);
               try
               {
                 prm.set(name, resolved);
               }
               catch (const std::exception &)
               {
                 throw InputError("Parameter '" + entry + "' = '" + value +
                                  "': the path resolved against the parameter file's folder ('" +
                                  resolved + "') is not an allowed value.");
               }
             });
  }
}
} // namespace granflow
