#pragma once

#include <sstream>
#include <string>

namespace granflow
{
/**
 * @brief Write @p content to @p path atomically: a temporary file in the same directory is
 * written, flushed and renamed over @p path, so a reader (or a crash) never sees a half file.
 * @throws std::runtime_error if the file cannot be written.
 */
void write_file_atomically(const std::string &path, const std::string &content);



/**
 * @brief A stream whose content lands in @p path only on commit(); if the writer is destroyed
 * without commit() (an exception, a failed solve), nothing is written and any older file stays.
 */
class AtomicOutputFile
{
public:
  explicit AtomicOutputFile(std::string path);

  /** @brief The stream to write to. */
  std::ostream &stream() { return buffer; }

  /** @brief Move the content into place (temp file + rename). */
  void commit();

private:
  std::string        path;
  std::ostringstream buffer;
  bool               committed = false;
};
} // namespace granflow
