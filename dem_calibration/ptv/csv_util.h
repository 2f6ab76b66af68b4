#pragma once

#include <string>
#include <vector>

namespace granflow::ptv::detail
{
/** @brief Split one CSV line at commas (no quoting), trimming blanks around each field. */
std::vector<std::string> split_csv_line(const std::string &line);

/** @brief Lower-case copy of @p s. */
std::string lower(std::string s);

/**
 * @brief Parse a finite double from the whole of @p field.
 * @return false if it is not a number (or not finite).
 */
bool parse_double(const std::string &field, double &value);
} // namespace granflow::ptv::detail
