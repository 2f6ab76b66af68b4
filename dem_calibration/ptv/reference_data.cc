#include "dem_calibration/ptv/reference_data.h"

#include "core/input_error.h"
#include "dem_calibration/ptv/csv_util.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>

namespace granflow::ptv
{
std::vector<ReferenceSurfaceBand> read_reference_surface_bands(const std::string &path)
{
  std::ifstream in(path);
  if (!in)
    throw InputError("Cannot open reference table '" + path + "'.");
  std::string line;
  std::size_t line_number = 0;
  bool        header      = false;
  while (!header && std::getline(in, line))
  {
    ++line_number; // '#' lines (e.g. units) and blank lines before the header are comments
    header = line.find_first_not_of(" \t\r") != std::string::npos && line[0] != '#';
  }
  if (!header)
    throw InputError("Reference table '" + path + "' is empty.");
  std::map<std::string, std::size_t> column;
  const auto                         names = detail::split_csv_line(line);
  for (std::size_t i = 0; i < names.size(); ++i)
    column[detail::lower(names[i])] = i;
  for (const char *c : {"series",
                        "liquid",
                        "saturation",
                        "f_rev_per_s",
                        "h_mm",
                        "w_mm",
                        "r_c_mm",
                        "slip",
                        "source"})
    if (column.count(c) == 0)
      throw InputError("Reference table '" + path + "' has no column '" + c + "'.");

  std::vector<ReferenceSurfaceBand> bands;
  while (std::getline(in, line))
  {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#')
      continue;
    const auto f = detail::split_csv_line(line);
    if (f.size() < names.size())
      throw InputError("Reference table '" + path + "' line " + std::to_string(line_number) +
                       ": too few fields.");
    auto number = [&](const char *name, bool may_be_empty)
    {
      const auto &s = f[column.at(name)];
      double      v = 0.0;
      if (s.empty() && may_be_empty)
        return std::numeric_limits<double>::quiet_NaN();
      if (!detail::parse_double(s, v))
        throw InputError("Reference table '" + path + "' line " + std::to_string(line_number) +
                         ": column '" + name + "' = '" + s + "' is not a number.");
      return v;
    };
    ReferenceSurfaceBand b;
    b.series     = f[column.at("series")];
    b.liquid     = f[column.at("liquid")];
    b.saturation = number("saturation", false);
    b.f          = number("f_rev_per_s", false);
    b.H          = 1e-3 * number("h_mm", false);
    b.W          = 1e-3 * number("w_mm", false);
    b.R_c        = 1e-3 * number("r_c_mm", false);
    b.slip       = number("slip", true);
    b.source     = f[column.at("source")];
    bands.push_back(b);
  }
  return bands;
}
} // namespace granflow::ptv
