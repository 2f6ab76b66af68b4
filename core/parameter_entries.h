#pragma once

#include "core/parameter_helpers.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace granflow
{
/**
 * @brief One list of entries for both halves of a parameter block. A block writes its entries
 * once, as `template <class Entries> void entries(Entries &e, Block &b)` calling
 * `e.enter("Section")`, `e("Name", b.member, pattern, "doc")`, `e.leave()`; `declare_parameters`
 * runs it with DeclareEntries on a default-constructed block (the defaults come from the
 * members) and `parse_parameters` with ParseEntries on the block itself. Values are read from
 * the handler when parse_parameters runs (no bound references outlive the call), so a copied
 * handler, `--set` overrides and several blocks parsed from one handler behave as with
 * explicit `prm.get` calls. Checks, unit conversions and path resolution stay in
 * parse_parameters after the list has been read.
 */
class DeclareEntries
{
public:
  /** @param[in] precision significant digits of floating-point defaults. */
  explicit DeclareEntries(dealii::ParameterHandler &prm, const int precision = 12)
      : prm(prm)
      , precision(precision)
  {
  }

  void enter(const std::string &section) { prm.enter_subsection(section); }

  void leave() { prm.leave_subsection(); }

  /** @brief A number, bool or string entry with the current value as its default. */
  template <typename T>
  void operator()(const std::string                   &name,
                  const T                             &value,
                  const dealii::Patterns::PatternBase &pattern,
                  const std::string                   &doc)
  {
    if constexpr (std::is_same_v<T, std::string>)
      prm.declare_entry(name, value, pattern, doc);
    else if constexpr (std::is_floating_point_v<T>)
      prm.declare_entry(name, number_string(static_cast<double>(value), precision), pattern, doc);
    else
      prm.declare_entry(name, number_string(value), pattern, doc);
  }

  /**
   * @brief An entry read by @p read (unit conversions, derived members): declared with the
   * text @p default_text.
   */
  template <typename Read>
  void operator()(const std::string                   &name,
                  const std::string                   &default_text,
                  const dealii::Patterns::PatternBase &pattern,
                  const std::string                   &doc,
                  Read &&)
  {
    prm.declare_entry(name, default_text, pattern, doc);
  }

  /**
   * @brief An entry of a member whose default is written as the text @p default_text (as in
   * the thesis tables, "0.5e-3"), not from the member.
   */
  template <typename T>
  void operator()(const std::string &name,
                  const T &,
                  const std::string                   &default_text,
                  const dealii::Patterns::PatternBase &pattern,
                  const std::string                   &doc)
  {
    prm.declare_entry(name, default_text, pattern, doc);
  }

  /** @brief A comma-separated list of names, default "a, b, ...". */
  void operator()(const std::string                   &name,
                  const std::vector<std::string>      &values,
                  const dealii::Patterns::PatternBase &pattern,
                  const std::string                   &doc)
  {
    std::string list;
    for (const auto &x : values)
      list += (list.empty() ? "" : ", ") + x;
    prm.declare_entry(name, list, pattern, doc);
  }

  /** @brief A list of numbers, default "x0, x1, ...". */
  void operator()(const std::string                   &name,
                  const std::vector<double>           &values,
                  const dealii::Patterns::PatternBase &pattern,
                  const std::string                   &doc)
  {
    std::string list;
    for (const double x : values)
      list += (list.empty() ? "" : ", ") + number_string(x, precision);
    prm.declare_entry(name, list, pattern, doc);
  }

  /** @brief A Selection entry of the names in @p names. */
  template <typename Enum>
  void operator()(const std::string                               &name,
                  const Enum                                      &value,
                  const std::vector<std::pair<std::string, Enum>> &names,
                  const std::string                               &doc)
  {
    prm.declare_entry(
        name, enum_name(value, names), dealii::Patterns::Selection(selection_of(names)), doc);
  }

private:
  dealii::ParameterHandler &prm;
  const int                 precision;
};



/**
 * @brief The reading half of DeclareEntries: fills each member from the handler. It reads by
 * subsection path relative to the handler's current subsection and leaves the handler as it
 * is, so it also reads a const handler.
 */
class ParseEntries
{
public:
  /**
   * @param[in] prefix the subsection path the handler is in when the list starts ("" at the
   * top level), for the entry names of enum errors.
   */
  explicit ParseEntries(const dealii::ParameterHandler &prm, const std::string &prefix = "")
      : prm(prm)
      , prefix(prefix.empty() ? "" : prefix + "/")
  {
  }

  void enter(const std::string &section) { path.push_back(section); }

  void leave() { path.pop_back(); }

  template <typename T>
  void operator()(const std::string &name,
                  T                 &value,
                  const dealii::Patterns::PatternBase &,
                  const std::string &)
  {
    if constexpr (std::is_same_v<T, std::string>)
      value = prm.get(path, name);
    else if constexpr (std::is_same_v<T, bool>)
      value = prm.get_bool(path, name);
    else if constexpr (std::is_floating_point_v<T>)
      value = prm.get_double(path, name);
    else
      value = static_cast<T>(prm.get_integer(path, name));
  }

  template <typename Read>
  void operator()(const std::string &name,
                  const std::string &,
                  const dealii::Patterns::PatternBase &,
                  const std::string &,
                  Read &&read)
  {
    read(prm.get(path, name));
  }

  /** @brief The member of an entry with a text default: read as any other. */
  template <typename T>
  void operator()(const std::string &name,
                  T                 &value,
                  const std::string &,
                  const dealii::Patterns::PatternBase &pattern,
                  const std::string                   &doc)
  {
    (*this)(name, value, pattern, doc);
  }

  /** @brief The non-empty items, trimmed (split_list). */
  void operator()(const std::string        &name,
                  std::vector<std::string> &values,
                  const dealii::Patterns::PatternBase &,
                  const std::string &)
  {
    values = split_list(prm.get(path, name));
  }

  void operator()(const std::string   &name,
                  std::vector<double> &values,
                  const dealii::Patterns::PatternBase &,
                  const std::string &)
  {
    values.clear();
    for (const auto &x : dealii::Utilities::split_string_list(prm.get(path, name)))
      values.push_back(dealii::Utilities::string_to_double(x));
  }

  template <typename Enum>
  void operator()(const std::string                               &name,
                  Enum                                            &value,
                  const std::vector<std::pair<std::string, Enum>> &names,
                  const std::string &)
  {
    std::string entry = prefix;
    for (const auto &section : path)
      entry += section + "/";
    value = parse_enum(entry + name, prm.get(path, name), names);
  }

private:
  const dealii::ParameterHandler &prm;
  const std::string               prefix;
  std::vector<std::string>        path;
};


/**
 * @brief `declare_parameters` of @p Block: its entry list `entries(Entries &, Block &)` (found by
 * argument-dependent lookup, so declare it in the block's namespace, not an unnamed one) run on a
 * default-constructed block.
 */
template <class Block>
void declare_entries(dealii::ParameterHandler &prm, const int precision = 12)
{
  Block          defaults;
  DeclareEntries e(prm, precision);
  entries(e, defaults);
}



/** @brief `parse_parameters` of @p block: the same entry list read into it. */
template <class Block>
void parse_entries(const dealii::ParameterHandler &prm,
                   Block                          &block,
                   const std::string              &prefix = "")
{
  ParseEntries e(prm, prefix);
  entries(e, block);
}
} // namespace granflow
