#include "core/progress.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <unistd.h>

namespace granflow
{
std::string format_duration(const double seconds)
{
  if (!std::isfinite(seconds) || seconds < 0.0)
    return "?";
  const long         s = std::lround(seconds);
  std::ostringstream out;
  if (s < 60)
    out << s << " s";
  else if (s < 3600)
    out << s / 60 << " min " << s % 60 << " s";
  else
  {
    out << s / 3600 << " h ";
    const long minutes = (s % 3600) / 60;
    out << (minutes < 10 ? "0" : "") << minutes << " min";
  }
  return out.str();
}



Progress::Progress(std::string  who,
                   const double total,
                   std::string  unit,
                   const double log_interval,
                   const double tty_interval)
    : who(std::move(who))
    , unit(std::move(unit))
    , total(total)
    , log_interval(log_interval)
    , tty_interval(tty_interval)
    , tty(::isatty(fileno(stderr)) != 0)
    , start(std::chrono::steady_clock::now())
    , last(start)
{
}



double Progress::elapsed() const
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}



void Progress::update(const double done, const std::string &detail)
{
  last_done        = done;
  const auto   now = std::chrono::steady_clock::now();
  const double dt  = std::chrono::duration<double>(now - last).count();
  if (dt < (tty ? tty_interval : log_interval))
    return;
  last = now;
  print(done, detail, false);
}



void Progress::finish(const std::string &detail)
{
  print(last_done, detail, true);
}



void Progress::print(const double done, const std::string &detail, const bool final)
{
  const double       t = elapsed();
  std::ostringstream line;
  line << who << ": " << done;
  if (total > 0.0)
    line << " / " << total;
  line << " " << unit;
  if (total > 0.0)
    line << " (" << std::lround(100.0 * done / total) << "%)";
  if (!detail.empty())
    line << " | " << detail;
  line << " | elapsed " << format_duration(t);
  if (total > 0.0 && !final)
    line << " | ETA " << (done > 0.0 ? format_duration(t * (total - done) / done) : "?");
  if (tty)
  {
    std::fprintf(stderr, "\r%s   %s", line.str().c_str(), final ? "\n" : "");
  }
  else
    std::fprintf(stderr, "%s\n", line.str().c_str());
  std::fflush(stderr);
}
} // namespace granflow
