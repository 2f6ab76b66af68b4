#pragma once

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace granflow
{
/** @brief granflow's version (the CMake project version), e.g. `0.1.0`. */
std::string version();



/**
 * @brief The git commit the build was configured from (12 hex digits), or `unknown` when the
 * sources were not a git checkout (e.g. a release tarball; CMake option GRANFLOW_GIT_HASH).
 */
std::string git_hash();



/** @brief What `granflow --version` prints: `granflow 0.1.0 (git 0123456789ab)`. */
std::string version_string();



/**
 * @brief Record which build wrote a result: sets `granflow_version` and `git_hash` in
 * @p summary (every summary.json and report JSON of granflow carries them).
 */
void add_build_info(nlohmann::json &summary);



/**
 * @brief The folder of the Python scripts granflow calls (plots): the environment variable
 * `GRANFLOW_SCRIPTS_DIR` if set; else `share/granflow/scripts` of the installation the running
 * executable belongs to (`cmake --install`); else `scripts/` of the source tree it was built from.
 */
std::string scripts_directory();



/** @brief False when the environment variable GRANFLOW_PLOTS is `0` (batch runs, test suites). */
bool plots_enabled();



/**
 * @brief Run the plotting script @p script (a file in scripts_directory()) with @p arguments
 * under python3. A plot is a convenience: this never throws and never fails a run. When python3,
 * the script or matplotlib is missing, or the script fails, it prints one notice on stderr
 * (`<who>: notice: <what> not written (...); <complete>`) and returns false. Does nothing (and
 * returns false) when plots_enabled() is false.
 */
bool run_plot_script(const std::string              &who,
                     const std::string              &script,
                     const std::vector<std::string> &arguments,
                     const std::string              &what,
                     const std::string              &complete);
} // namespace granflow
