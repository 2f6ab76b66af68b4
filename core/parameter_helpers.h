#pragma once

#include "core/input_error.h"

#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace granflow
{
/**
 * @brief Small helpers every `declare_parameters` / `parse_parameters` pair uses: numbers as
 * default strings, range errors that name the entry, throwing name-to-enum parsing.
 */

/** @brief @p x as a default-value string with @p precision significant digits. */
std::string number_string(double x, int precision = 12);

/** @brief `true` / `false` as deal.II's Bool pattern spells them. */
inline std::string number_string(const bool x)
{
  return x ? "true" : "false";
}

/** @brief An integer (count, index, seed) as a default-value string, all digits. */
template <typename Integer,
          std::enable_if_t<std::is_integral_v<Integer> && !std::is_same_v<Integer, bool>, int> = 0>
std::string number_string(const Integer x)
{
  return std::to_string(x);
}

/**
 * @brief Throw InputError "Parameter '@p entry' = value is out of range: @p range."; the value
 * is printed with 12 significant digits.
 */
[[noreturn]] void
throw_out_of_range(const std::string &entry, double value, const std::string &range);

/** @brief Throw (as throw_out_of_range) unless @p value is finite and > 0. */
void require_positive(const std::string &entry, double value);

/** @brief The non-empty items of a comma-separated list, whitespace trimmed. */
std::vector<std::string> split_list(const std::string &list);

/**
 * @brief The enum value named @p value among @p names. An unknown name is an InputError naming
 * @p entry, the value and every allowed name; there is no silent fallback.
 */
template <typename Enum>
Enum parse_enum(const std::string                               &entry,
                const std::string                               &value,
                const std::vector<std::pair<std::string, Enum>> &names)
{
  std::string allowed;
  for (const auto &[name, e] : names)
  {
    if (name == value)
      return e;
    allowed += (allowed.empty() ? "" : " | ") + name;
  }
  throw InputError("Parameter '" + entry + "' = '" + value +
                   "' is not one of the allowed values: " + allowed + ".");
}

/** @brief The name of @p e among @p names (the inverse of parse_enum). */
template <typename Enum>
std::string enum_name(const Enum e, const std::vector<std::pair<std::string, Enum>> &names)
{
  for (const auto &[name, x] : names)
    if (x == e)
      return name;
  throw std::logic_error("enum_name: value not in the table");
}

/** @brief "a|b|c": the deal.II Selection pattern of @p names. */
template <typename Enum>
std::string selection_of(const std::vector<std::pair<std::string, Enum>> &names)
{
  std::string s;
  for (const auto &[name, e] : names)
    s += (s.empty() ? "" : "|") + name;
  return s;
}
} // namespace granflow
