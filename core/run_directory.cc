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



void RunDirectory::replace_results(const RunDirectory                             &staging,
                                   const std::string                              &marker,
                                   const std::function<bool(const std::string &)> &is_result) const
{
  namespace fs = std::filesystem;
  fs::remove(file(marker));
  for (const auto &entry : fs::directory_iterator(directory))
  {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && is_result(name) && !fs::exists(staging.file(name)))
      fs::remove(entry.path());
  }
  for (const auto &entry : fs::directory_iterator(staging.path()))
  {
    const std::string name = entry.path().filename().string();
    if (name != marker)
      fs::rename(entry.path(), file(name));
  }
  if (fs::exists(staging.file(marker)))
    fs::rename(staging.file(marker), file(marker));
  fs::remove_all(staging.path());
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



RunDirectory begin_staged_results(const RunDirectory &output, const MPI_Comm comm)
{
  const std::string path = output.file(".incomplete");
  int               rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0)
  {
    std::filesystem::remove_all(path);
    const RunDirectory created(path);
  }
  MPI_Barrier(comm);
  return RunDirectory(path);
}



void commit_staged_results(const RunDirectory &output,
                           const RunDirectory &staging,
                           const MPI_Comm      comm)
{
  MPI_Barrier(comm);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0)
  {
    const auto is_result = [](const std::string &name)
    {
      const std::string extension = std::filesystem::path(name).extension().string();
      return extension == ".csv" || extension == ".json" || extension == ".vtu" ||
             extension == ".pvtu" || extension == ".pvd" || extension == ".h5" ||
             extension == ".xdmf";
    };
    output.replace_results(staging, "summary.json", is_result);
  }
  MPI_Barrier(comm);
}
} // namespace granflow
