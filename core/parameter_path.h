#pragma once

#include <string>
#include <vector>

namespace granflow
{
/**
 * @brief The parts of a parameter path "Subsection/.../Entry" split at '/', empty parts kept
 * ("" gives one empty part), so the last part is always the entry name.
 */
std::vector<std::string> split_parameter_path(const std::string &path);
} // namespace granflow
