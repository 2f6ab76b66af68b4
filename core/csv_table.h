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

  /** @brief How read() treats files written by hand or by other programs. */
  struct ReadOptions
  {
    /** @brief Store the header names in lower case, so "Frame,X,Y" has the columns frame, x, y
     *  (user files whose column names are matched case-insensitively). */
    bool lower_case_names = false;
    /** @brief Accept rows with more fields than the header and drop the extra ones (by
     *  default a row must have exactly as many fields as the header). */
    bool allow_extra_fields = false;
  };

  /**
   * @brief Read @p path: '#' lines and blank lines are skipped, the first other line is the
   * header, fields are trimmed of blanks. @throws InputError if it cannot be read, has no
   * header or a row has the wrong number of fields.
   */
  static CsvTable read(const std::string &path, const ReadOptions &options);

  /** @brief read() with the default options. */
  static CsvTable read(const std::string &path) { return read(path, ReadOptions()); }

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

  /** @brief Line of the file row @p row (0-based) was read from; 0 for rows added in memory. */
  std::size_t line_number(std::size_t row) const { return lines.at(row); }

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
  std::vector<std::size_t>              lines; // file line of each row
};



/**
 * @brief The finite number spelled by @p field up to its last character (leading blanks are
 * skipped, as by strtod; nothing may follow the number).
 * @return false, leaving @p value unspecified, if @p field is empty, not a number, "nan" or
 * infinite.
 */
bool parse_finite_number(const std::string &field, double &value);
} // namespace granflow
