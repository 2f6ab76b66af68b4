#include "core/parameter_helpers.h"

#include <deal.II/base/utilities.h>

#include <cmath>
#include <sstream>

namespace granflow
{
std::string number_string(const double x, const int precision)
{
  std::ostringstream s;
  s.precision(precision);
  s << x;
  return s.str();
}



void throw_out_of_range(const std::string &entry, const double value, const std::string &range)
{
  throw InputError("Parameter '" + entry + "' = " + number_string(value) +
                   " is out of range: " + range + ".");
}



void require_positive(const std::string &entry, const double value)
{
  if (!(value > 0.0) || !std::isfinite(value))
    throw_out_of_range(entry, value, "it must be > 0");
}



std::vector<std::string> split_list(const std::string &list)
{
  std::vector<std::string> out;
  for (const auto &x : dealii::Utilities::split_string_list(list, ','))
    if (!x.empty())
      out.push_back(x);
  return out;
}
} // namespace granflow
