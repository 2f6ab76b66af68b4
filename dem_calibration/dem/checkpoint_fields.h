#pragma once

#include "dem_calibration/dem/vector3.h"

#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace granflow::dem
{
/**
 * @brief DEM checkpoint files of named, typed fields (format version 4).
 *
 * Layout (little-endian, as written by the machine): the magic number "granflow" (u64), the
 * format version (u32), the number of fields (u64), then per field its name (u32 length and the
 * characters), a type tag (u8), the number of elements (u64) and the elements. A scalar is one
 * element, an array any number, text its characters. Versions 2 and 3 were the raw engine
 * state in a fixed order (Engine::load still reads them).
 *
 * A reader asks for every field by name and type: a missing field or one of another type is an
 * InputError naming the file and the field, and so is a field nobody asked for (finish()), so
 * that a field added to the writer is never dropped or defaulted silently. A field added later
 * gets its default for older files explicitly (has()).
 */
namespace checkpoint
{
/** @brief "granflow" in ASCII, the first eight bytes of every DEM checkpoint. */
constexpr std::uint64_t magic = 0x6772616e666c6f77ULL;
/** @brief The version written now. */
constexpr std::uint32_t version = 4;
/** @brief The versions Engine::load reads. */
constexpr const char *supported_versions = "2, 3, 4";

/** @brief Type tag of a field. */
enum class Type : std::uint8_t
{
  f64     = 1,
  u64     = 2,
  i64     = 3,
  u32     = 4,
  u8      = 5,
  boolean = 6,
  vector3 = 7,
  text    = 8
};

/** @brief The tag of a C++ element type. */
template <typename T>
constexpr Type type_of()
{
  if constexpr (std::is_same_v<T, double>)
    return Type::f64;
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return Type::u64;
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return Type::i64;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return Type::u32;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return Type::u8;
  else if constexpr (std::is_same_v<T, bool>)
    return Type::boolean;
  else if constexpr (std::is_same_v<T, V3>)
    return Type::vector3;
  else
    static_assert(!sizeof(T), "no checkpoint type for this element type");
}

/** @brief Name of a type tag ("f64", ...), for messages. */
const char *type_name(Type t);

/** @brief Bytes of one element of @p t (1 for text). */
std::size_t element_size(Type t);
} // namespace checkpoint



/** @brief Collects named fields and writes them as one version-4 checkpoint. */
class CheckpointWriter
{
public:
  /** @brief A scalar field. */
  template <typename T>
  void add(const std::string &name, const T &value)
  {
    add_raw(name, checkpoint::type_of<T>(), 1, &value);
  }
  /** @brief An array field. */
  template <typename T>
  void add(const std::string &name, const std::vector<T> &values)
  {
    static_assert(!std::is_same_v<T, bool>, "write bool arrays element by element");
    add_raw(name, checkpoint::type_of<T>(), values.size(), values.data());
  }
  /** @brief A text field. */
  void add_text(const std::string &name, const std::string &text);
  /** @brief add(), under the name a field list shares with CheckpointReader::field. */
  template <typename T>
  void field(const std::string &name, const T &value)
  {
    add(name, value);
  }

  /** @brief Header and every field, in the order they were added. */
  void write(std::ostream &out) const;

private:
  struct Field
  {
    std::string      name;
    checkpoint::Type type;
    std::uint64_t    count;
    std::string      bytes;
  };
  void
  add_raw(const std::string &name, checkpoint::Type type, std::uint64_t count, const void *data);
  std::vector<Field> fields;
};



/** @brief The fields of a version-4 checkpoint, read by name. */
class CheckpointReader
{
public:
  /** @brief Read every field from @p in, whose header (magic and version 4) has been read;
   * @p source names the file in messages. */
  CheckpointReader(std::istream &in, const std::string &source);

  /** @brief Whether the field @p name exists. */
  bool has(const std::string &name) const;
  /** @brief The scalar field @p name (InputError if missing, of another type or an array). */
  template <typename T>
  T get(const std::string &name)
  {
    T value{};
    get_raw(name, checkpoint::type_of<T>(), 1, true, &value);
    return value;
  }
  /** @brief The array field @p name. */
  template <typename T>
  std::vector<T> get_array(const std::string &name)
  {
    static_assert(!std::is_same_v<T, bool>, "read bool arrays element by element");
    std::vector<T> values(count_of(name, checkpoint::type_of<T>()));
    get_raw(name, checkpoint::type_of<T>(), values.size(), false, values.data());
    return values;
  }
  /** @brief The text field @p name. */
  std::string get_text(const std::string &name);
  /** @brief get() or get_array() into @p value, under the name a field list shares with
   * CheckpointWriter::field. */
  template <typename T>
  void field(const std::string &name, T &value)
  {
    value = get<T>(name);
  }
  template <typename T>
  void field(const std::string &name, std::vector<T> &values)
  {
    values = get_array<T>(name);
  }
  /** @brief InputError unless every field was read (a field of a newer writer is not dropped). */
  void finish() const;
  /** @brief The file, for messages. */
  const std::string &source() const { return source_name; }

private:
  struct Field
  {
    checkpoint::Type type;
    std::uint64_t    count;
    std::string      bytes;
    bool             read = false;
  };
  Field        &find(const std::string &name, checkpoint::Type type);
  std::uint64_t count_of(const std::string &name, checkpoint::Type type);
  void          get_raw(
               const std::string &name, checkpoint::Type type, std::uint64_t count, bool scalar, void *data);
  std::string                  source_name;
  std::map<std::string, Field> fields;
};
} // namespace granflow::dem
