#pragma once

#include <map>
#include <string>
#include <vector>

namespace granflow
{
/**
 * @brief A numeric table with named columns, as the CSV files granflow writes and reads
 * (shear_band.csv, refinement.csv, ...): one header line of column names, '#' lines are
 * comments (e.g. units). Fields are kept as text; column() converts a column to numbers
 * ("nan" allowed) and text_column() returns it as written (e.g. a `source` column).
 */
class CsvTable
{
public:
  CsvTable() = default;

  /** @brief A table with these columns and no rows. */
  explicit CsvTable(std::vector<std::string> column_names);

  /**
   * @brief Read @p path. @throws InputError if it cannot be read, has no header, a row has the
   * wrong number of fields or a field is not a number.
   */
  static CsvTable read(const std::string &path);

  /** @brief Column names in file order. */
  const std::vector<std::string> &columns() const { return names; }

  /** @brief True if a column @p name exists. */
  bool has_column(const std::string &name) const;

  /**
   * @brief The values of column @p name as numbers.
   * @throws InputError naming the file and column if it is missing or a field is not a number.
   */
  std::vector<double> column(const std::string &name) const;

  /** @brief The fields of column @p name as written. @throws InputError if missing. */
  const std::vector<std::string> &text_column(const std::string &name) const;

  /** @brief Number of rows. */
  std::size_t n_rows() const { return names.empty() ? 0 : data.front().size(); }

  /** @brief Append a row (one value per column, in column order). */
  void add_row(const std::vector<double> &values);

  /** @brief Append a row of fields as text. */
  void add_text_row(const std::vector<std::string> &fields);

  /** @brief CSV text: optional '#' comment lines, the header, the rows (17 significant digits). */
  std::string to_string(const std::vector<std::string> &comments = {}) const;

  /** @brief Where the table was read from ("" if built in memory); used in messages. */
  const std::string &source() const { return origin; }

private:
  std::vector<std::string>              names;
  std::vector<std::vector<std::string>> data; // data[column][row]
  std::map<std::string, std::size_t>    index;
  std::string                           origin;
};
} // namespace granflow
