#pragma once

#include <string>
#include <vector>

namespace granflow
{
/**
 * @brief Run `executable solve parameter_file --set o ...` in a child process (fork + execv),
 * its stdout and stderr redirected to log_file; waits for it.
 *
 * Used where one granflow command drives another only through files (sweep, the nonlocal
 * width fit of calibrate), so a failing solve cannot take the driver down with it.
 * @return the child's exit code, or 128 + signal number when it was killed; 127 when execv failed.
 * @throws ComputationError when the child process cannot be created (message starts with `who`).
 */
int run_solve_process(const std::string              &who,
                      const std::string              &executable,
                      const std::string              &parameter_file,
                      const std::vector<std::string> &overrides,
                      const std::string              &log_file);
} // namespace granflow
