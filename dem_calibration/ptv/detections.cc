#include "dem_calibration/ptv/detections.h"

#include "core/input_error.h"
#include "dem_calibration/ptv/csv_util.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

namespace granflow::ptv
{
std::vector<Detection> read_detections_csv(const std::string &path)
{
  std::ifstream in(path);
  if (!in)
    throw InputError("Cannot open detections file '" + path +
                     "' (parameter 'Input/Detections file').");

  std::string                line;
  std::size_t                line_number = 0;
  std::map<std::string, int> column;
  std::size_t                n_columns = 0;
  while (std::getline(in, line))
  {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#')
      continue;
    const auto names = detail::split_csv_line(line);
    n_columns        = names.size();
    for (std::size_t i = 0; i < names.size(); ++i)
      column.emplace(detail::lower(names[i]), static_cast<int>(i));
    break;
  }
  if (column.empty())
    throw InputError("Detections file '" + path +
                     "' is empty: it needs a header line with the "
                     "columns frame,x,y (and optionally intensity).");
  for (const char *required : {"frame", "x", "y"})
    if (column.count(required) == 0)
      throw InputError("Detections file '" + path + "' has no column '" + required +
                       "': the header must name the columns frame,x,y (pixels; optional "
                       "intensity), found '" +
                       line + "'.");
  const int  c_frame = column["frame"], c_x = column["x"], c_y = column["y"];
  const auto it_intensity = column.find("intensity");
  const int  c_intensity  = it_intensity == column.end() ? -1 : it_intensity->second;

  std::vector<Detection> detections;
  while (std::getline(in, line))
  {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#')
      continue;
    const auto fields = detail::split_csv_line(line);
    auto       where  = [&]() { return "'" + path + "' line " + std::to_string(line_number); };
    if (fields.size() < n_columns)
      throw InputError("Detections file " + where() + ": " + std::to_string(fields.size()) +
                       " fields, the header has " + std::to_string(n_columns) + ".");
    auto number = [&](int c, const char *name)
    {
      double v = 0.0;
      if (!detail::parse_double(fields[c], v))
        throw InputError("Detections file " + where() + ": column '" + name + "' = '" + fields[c] +
                         "' is not a finite number.");
      return v;
    };
    Detection  d;
    const auto frame = number(c_frame, "frame");
    if (frame < 0 || frame != std::floor(frame) || frame > 2.0e9)
      throw InputError("Detections file " + where() + ": frame = '" + fields[c_frame] +
                       "' must be an integer >= 0.");
    d.frame     = static_cast<int>(frame);
    d.x         = number(c_x, "x");
    d.y         = number(c_y, "y");
    d.intensity = c_intensity >= 0 ? number(c_intensity, "intensity") : 0.0;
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
