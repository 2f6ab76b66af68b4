#include "core/build_info.h"

#include "core/child_process.h"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <system_error>

// Version, git hash at configure time, the scripts folder of the source tree and that of an
// installation relative to the installed executable (generated from core/build_config.h.in).
#include "granflow_build_config.h"

namespace granflow
{
std::string version()
{
  return GRANFLOW_VERSION;
}



std::string git_hash()
{
  return std::string(GRANFLOW_GIT_HASH).empty() ? "unknown" : GRANFLOW_GIT_HASH;
}



std::string version_string()
{
  return "granflow " + version() + " (git " + git_hash() + ")";
}



void add_build_info(nlohmann::json &summary)
{
  summary["granflow_version"] = version();
  summary["git_hash"]         = git_hash();
}



std::string scripts_directory()
{
  namespace fs = std::filesystem;
  if (const char *dir = std::getenv("GRANFLOW_SCRIPTS_DIR"); dir != nullptr && *dir != '\0')
    return dir;
  std::error_code ec;
  const fs::path  executable = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
  {
    const fs::path installed = executable.parent_path() / GRANFLOW_INSTALLED_SCRIPTS_DIR;
    if (fs::is_directory(installed, ec))
      return fs::weakly_canonical(installed, ec).string();
  }
  return GRANFLOW_SOURCE_SCRIPTS_DIR;
}



bool plots_enabled()
{
  const char *value = std::getenv("GRANFLOW_PLOTS");
  return value == nullptr || std::string(value) != "0";
}



bool run_plot_script(const std::string              &who,
                     const std::string              &script,
                     const std::vector<std::string> &arguments,
                     const std::string              &what,
                     const std::string              &complete)
{
  namespace fs = std::filesystem;
  if (!plots_enabled())
    return false;
  try
  {
    const fs::path path = fs::path(scripts_directory()) / script;
    if (!fs::exists(path))
    {
      std::cerr << who << ": notice: " << what << " not written (no plotting script "
                << path.string() << "); " << complete << "\n";
      return false;
    }
    // Debian's python3 (with python3-matplotlib) rather than whatever python3 is first on PATH.
    const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    std::vector<std::string> command = {python, path.string()};
    command.insert(command.end(), arguments.begin(), arguments.end());
    const int code = run_process(who, command, "");
    if (code == 0)
      return true;
    std::cerr << who << ": notice: " << what << " not written ("
              << (code == 127  ? "python3 not found"
                  : code == 75 ? "python3 has no matplotlib; install python3-matplotlib"
                               : "the plotting script " + script + " failed, exit code " +
                                     std::to_string(code))
              << "); " << complete << "\n";
  }
  catch (const std::exception &e)
  {
    std::cerr << who << ": notice: " << what << " not written (" << e.what() << "); " << complete
              << "\n";
  }
  return false;
}
} // namespace granflow
