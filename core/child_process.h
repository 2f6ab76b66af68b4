#pragma once

#include <optional>
#include <string>
#include <vector>

namespace granflow
{
/**
 * @brief Run @p command (program and arguments; the program is looked up on PATH unless it is a
 * path) in a child process (fork + execvp) and wait for it. With a non-empty @p log_file its
 * stdout and stderr go there; otherwise the child shares the caller's.
 * @return the child's exit code, or 128 + signal number when it was killed; 127 when execvp failed.
 * @throws ComputationError when the child process cannot be created (message starts with `who`).
 */
int run_process(const std::string              &who,
                const std::vector<std::string> &command,
                const std::string              &log_file);



/**
 * @brief Start @p command as run_process() does, but do not wait: returns the child's process
 * id, to be passed to wait_for_process() (several children can run at once).
 * @throws ComputationError when the child process cannot be created (message starts with `who`).
 */
int start_process(const std::string              &who,
                  const std::vector<std::string> &command,
                  const std::string              &log_file);



/**
 * @brief The exit code of the child @p pid started by start_process() (128 + signal number when
 * it was killed, 127 when execvp failed). With @p block false, std::nullopt while it still runs.
 */
std::optional<int> wait_for_process(int pid, bool block);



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
