#include "run_directory.h"

#include "atomic_file.h"
#include "input_error.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace granflow
{
RunDirectory::RunDirectory(std::string path)
    : directory(std::move(path))
{
  if (directory.empty())
    throw InputError("Output directory: the path is empty; give a directory name.");
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec || !std::filesystem::is_directory(directory))
    throw InputError("Output directory '" + directory + "' cannot be created: " + ec.message());
}



std::string RunDirectory::file(const std::string &name) const
{
  return (std::filesystem::path(directory) / name).string();
}



void RunDirectory::write(const std::string &name, const std::string &content) const
{
  write_file_atomically(file(name), content);
}



void RunDirectory::record_parameters(const ParameterInput           &input,
                                     const dealii::ParameterHandler &prm) const
{
  std::ostringstream original;
  if (!input.parameter_file.empty())
  {
    std::ifstream      in(input.parameter_file);
    std::ostringstream content;
    content << in.rdbuf();
    original << content.str();
  }
  else
    original << "# no parameter file given: defaults\n";
  for (const auto &assignment : input.overrides)
    original << "# --set \"" << assignment << "\"\n";
  write("original.prm", original.str());
  write("parameters.prm", parameters_as_prm(prm));
}
} // namespace granflow
