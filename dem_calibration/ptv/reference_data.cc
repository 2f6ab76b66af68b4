#include "dem_calibration/ptv/reference_data.h"

#include "core/csv_table.h"
#include "core/input_error.h"

#include <cmath>
#include <limits>

namespace granflow::ptv
{
std::vector<ReferenceSurfaceBand> read_reference_surface_bands(const std::string &path)
{
  // '#' lines (e.g. units) and blank lines are comments; column names in any case.
  CsvTable::ReadOptions options;
  options.lower_case_names   = true;
  options.allow_extra_fields = true;
  const CsvTable table       = CsvTable::read(path, options);
  for (const char *c : {"series",
                        "liquid",
                        "saturation",
                        "f_rev_per_s",
                        "h_mm",
                        "w_mm",
                        "r_c_mm",
                        "slip",
                        "source"})
    if (!table.has_column(c))
      throw InputError("Reference table '" + path + "' has no column '" + c + "'.");

  std::vector<ReferenceSurfaceBand> bands;
  for (std::size_t row = 0; row < table.n_rows(); ++row)
  {
    auto text   = [&](const char *name) { return table.text_column(name)[row]; };
    auto number = [&](const char *name, bool may_be_empty)
    {
      const std::string s = text(name);
      double            v = 0.0;
      if (s.empty() && may_be_empty)
        return std::numeric_limits<double>::quiet_NaN();
      if (!parse_finite_number(s, v))
        throw InputError("Reference table '" + path + "' line " +
                         std::to_string(table.line_number(row)) + ": column '" + name + "' = '" +
                         s + "' is not a number.");
      return v;
    };
    ReferenceSurfaceBand b;
    b.series     = text("series");
    b.liquid     = text("liquid");
    b.saturation = number("saturation", false);
    b.f          = number("f_rev_per_s", false);
    b.H          = 1e-3 * number("h_mm", false);
    b.W          = 1e-3 * number("w_mm", false);
    b.R_c        = 1e-3 * number("r_c_mm", false);
    b.slip       = number("slip", true);
    b.source     = text("source");
    bands.push_back(b);
  }
  return bands;
}
} // namespace granflow::ptv
