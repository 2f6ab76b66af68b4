#pragma once

#include <string>
#include <vector>

namespace granflow::ptv
{
/**
 * @brief One tracer detection in one camera frame, in image coordinates.
 */
struct Detection
{
  int    frame     = 0;   ///< frame index (frames are equally spaced, 1 / frame rate apart)
  double x         = 0.0; ///< column position [px]
  double y         = 0.0; ///< row position [px]
  double intensity = 0.0; ///< integrated brightness [a.u.]; 0 if the file has none
};



/**
 * @brief Read tracer detections from a CSV file with a header line naming the columns.
 *
 * Required columns: `frame`, `x`, `y` (pixels); optional `intensity`; further columns are
 * ignored, column order is free, names are case-insensitive. Lines starting with '#' and empty
 * lines are skipped. Frames must be integers >= 0; positions finite numbers.
 *
 * @throws InputError naming the file (and the column or line) when the file cannot be read,
 * a required column is missing, a value is not a number, or the file holds no detection.
 */
std::vector<Detection> read_detections_csv(const std::string &path);



/**
 * @brief The same file format as text: header `frame,x,y,intensity`, one detection a line,
 * preceded by @p comment lines (each written with a leading "# ").
 */
std::string detections_to_csv(const std::vector<Detection>   &detections,
                              const std::vector<std::string> &comment = {});
} // namespace granflow::ptv
