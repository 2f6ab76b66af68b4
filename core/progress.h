#pragma once

#include <chrono>
#include <string>

namespace granflow
{
/**
 * @brief Progress of a long loop on stderr, in the style of `granflow dem`:
 * `cg: 12 / 40 snapshots (30%) | t = 2.5 s | elapsed 1 min 10 s | ETA 2 min 43 s`.
 *
 * On a terminal (isatty) the line is redrawn in place with `\r` at most every @p tty_interval
 * seconds; otherwise (a log file, a batch job) one full line is printed at most every
 * @p log_interval seconds, so logs get no `\r` floods. finish() ends the line.
 */
class Progress
{
public:
  /**
   * @param[in] who   prefix, e.g. `cg`
   * @param[in] total units of work (0: unknown, no percentage and no ETA)
   * @param[in] unit  what is counted, e.g. `snapshots`
   */
  Progress(std::string who,
           double      total,
           std::string unit,
           double      log_interval = 30.0,
           double      tty_interval = 0.5);

  /** @brief @p done units are finished; @p detail is shown after the count. */
  void update(double done, const std::string &detail = "");

  /** @brief Print the final state (always) and end the line. */
  void finish(const std::string &detail = "");

  /** @brief Seconds since construction. */
  double elapsed() const;

private:
  void print(double done, const std::string &detail, bool final);

  std::string                           who, unit;
  double                                total, log_interval, tty_interval;
  bool                                  tty;
  double                                last_done = 0.0;
  std::chrono::steady_clock::time_point start, last;
};



/** @brief A duration for people: `45 s`, `3 min 20 s`, `2 h 05 min`. */
std::string format_duration(double seconds);
} // namespace granflow
