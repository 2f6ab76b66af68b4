#include "dem_calibration/ptv/detections.h"

#include "core/csv_table.h"
#include "core/input_error.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace granflow::ptv
{
std::vector<Detection> read_detections_csv(const std::string &path)
{
  if (!std::ifstream(path))
    throw InputError("Cannot open detections file '" + path +
                     "' (parameter 'Input/Detections file').");
  // Column names are matched case-insensitively and extra columns (and fields) are ignored:
  // detections come from other programs.
  CsvTable::ReadOptions options;
  options.lower_case_names   = true;
  options.allow_extra_fields = true;
  CsvTable table;
  try
  {
    table = CsvTable::read(path, options);
  }
  catch (const InputError &e)
  {
    throw InputError(std::string(e.what()) +
                     " A detections file needs a header line with the columns frame,x,y (and "
                     "optionally intensity).");
  }
  std::string header;
  for (const auto &name : table.columns())
    header += (header.empty() ? "" : ",") + name;
  for (const char *required : {"frame", "x", "y"})
    if (!table.has_column(required))
      throw InputError("Detections file '" + path + "' has no column '" + required +
                       "': the header must name the columns frame,x,y (pixels; optional "
                       "intensity), found '" +
                       header + "'.");
  const bool  with_intensity = table.has_column("intensity");
  const auto &frames = table.text_column("frame"), &xs = table.text_column("x"),
             &ys = table.text_column("y");

  std::vector<Detection> detections;
  for (std::size_t row = 0; row < table.n_rows(); ++row)
  {
    auto where  = [&]() { return "'" + path + "' line " + std::to_string(table.line_number(row)); };
    auto number = [&](const std::string &field, const char *name)
    {
      double v = 0.0;
      if (!parse_finite_number(field, v))
        throw InputError("Detections file " + where() + ": column '" + name + "' = '" + field +
                         "' is not a finite number.");
      return v;
    };
    Detection  d;
    const auto frame = number(frames[row], "frame");
    if (frame < 0 || frame != std::floor(frame) || frame > 2.0e9)
      throw InputError("Detections file " + where() + ": frame = '" + frames[row] +
                       "' must be an integer >= 0.");
    d.frame     = static_cast<int>(frame);
    d.x         = number(xs[row], "x");
    d.y         = number(ys[row], "y");
    d.intensity = with_intensity ? number(table.text_column("intensity")[row], "intensity") : 0.0;
    detections.push_back(d);
  }
  if (detections.empty())
    throw InputError("Detections file '" + path + "' holds no detection (only a header).");
  return detections;
}



std::string detections_to_csv(const std::vector<Detection>   &detections,
                              const std::vector<std::string> &comment)
{
  std::ostringstream out;
  for (const auto &c : comment)
    out << "# " << c << "\n";
  out << "frame,x,y,intensity\n" << std::fixed << std::setprecision(3);
  for (const auto &d : detections)
    out << d.frame << ',' << d.x << ',' << d.y << ',' << d.intensity << '\n';
  return out.str();
}
} // namespace granflow::ptv
