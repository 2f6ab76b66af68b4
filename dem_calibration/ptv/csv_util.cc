#include "dem_calibration/ptv/csv_util.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace granflow::ptv::detail
{
std::vector<std::string> split_csv_line(const std::string &line)
{
  std::vector<std::string> fields;
  std::string              field;
  auto                     flush = [&]()
  {
    const auto begin = field.find_first_not_of(" \t\r");
    const auto end   = field.find_last_not_of(" \t\r");
    fields.push_back(begin == std::string::npos ? "" : field.substr(begin, end - begin + 1));
    field.clear();
  };
  for (const char c : line)
  {
    if (c == ',')
      flush();
    else
      field += c;
  }
  flush();
  return fields;
}



std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}



bool parse_double(const std::string &field, double &value)
{
  if (field.empty())
    return false;
  char *end = nullptr;
  value     = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size() && std::isfinite(value);
}
} // namespace granflow::ptv::detail
