#include "core/child_process.h"

#include "core/input_error.h"

#include <cerrno>
#include <cstdio>
#include <iostream>
#include <sys/wait.h>
#include <unistd.h>

namespace granflow
{
int start_process(const std::string              &who,
                  const std::vector<std::string> &command,
                  const std::string              &log_file)
{
  if (command.empty())
    throw ComputationError(who + ": no command to run.");
  std::vector<std::string> args = command;
  // Buffered output would otherwise be written twice, once by each process.
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = ::fork();
  if (pid < 0)
    throw ComputationError(who + ": fork failed; cannot run " + command.front() + ".");
  if (pid == 0)
  {
    if (!log_file.empty())
    {
      std::FILE *log = std::fopen(log_file.c_str(), "w");
      if (log)
      {
        ::dup2(fileno(log), STDOUT_FILENO);
        ::dup2(fileno(log), STDERR_FILENO);
      }
    }
    std::vector<char *> argv;
    for (auto &a : args)
      argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execvp(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}



std::optional<int> wait_for_process(const int pid, const bool block)
{
  int   status = 0;
  pid_t done   = 0;
  while ((done = ::waitpid(pid, &status, block ? 0 : WNOHANG)) < 0 && errno == EINTR)
  {
  }
  if (done == 0)
    return std::nullopt; // still running
  if (done < 0)
    return 128; // not our child any more (reaped elsewhere): treat as killed
  if (WIFEXITED(status))
    return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}



int run_process(const std::string              &who,
                const std::vector<std::string> &command,
                const std::string              &log_file)
{
  return *wait_for_process(start_process(who, command, log_file), true);
}



int run_solve_process(const std::string              &who,
                      const std::string              &executable,
                      const std::string              &parameter_file,
                      const std::vector<std::string> &overrides,
                      const std::string              &log_file)
{
  std::vector<std::string> args = {executable, "solve", parameter_file};
  for (const auto &o : overrides)
  {
    args.push_back("--set");
    args.push_back(o);
  }
  return run_process(who, args, log_file);
}
} // namespace granflow
