#include "dem_calibration/dem/checkpoint_fields.h"

#include "core/input_error.h"

#include <cstring>
#include <istream>
#include <ostream>

namespace granflow::dem
{
namespace checkpoint
{
const char *type_name(const Type t)
{
  switch (t)
  {
    case Type::f64:
      return "f64";
    case Type::u64:
      return "u64";
    case Type::i64:
      return "i64";
    case Type::u32:
      return "u32";
    case Type::u8:
      return "u8";
    case Type::boolean:
      return "bool";
    case Type::vector3:
      return "vector3";
    case Type::text:
      return "text";
  }
  return "unknown";
}



std::size_t element_size(const Type t)
{
  switch (t)
  {
    case Type::f64:
    case Type::u64:
    case Type::i64:
      return 8;
    case Type::u32:
      return 4;
    case Type::u8:
    case Type::boolean:
    case Type::text:
      return 1;
    case Type::vector3:
      return sizeof(V3);
  }
  return 0;
}
} // namespace checkpoint

namespace
{
template <typename T>
void put(std::ostream &out, const T &value)
{
  out.write(reinterpret_cast<const char *>(&value), sizeof(T));
}
template <typename T>
void read_value(std::istream &in, T &value, const std::string &source)
{
  in.read(reinterpret_cast<char *>(&value), sizeof(T));
  if (!in)
    throw InputError("DEM checkpoint " + source + " is truncated or corrupt");
}
} // namespace



void CheckpointWriter::add_raw(const std::string     &name,
                               const checkpoint::Type type,
                               const std::uint64_t    count,
                               const void            *data)
{
  const std::size_t bytes = count * checkpoint::element_size(type);
  fields.push_back({name, type, count, std::string(static_cast<const char *>(data), bytes)});
}



void CheckpointWriter::add_text(const std::string &name, const std::string &text)
{
  add_raw(name, checkpoint::Type::text, text.size(), text.data());
}



void CheckpointWriter::write(std::ostream &out) const
{
  put(out, checkpoint::magic);
  put(out, checkpoint::version);
  put(out, std::uint64_t(fields.size()));
  for (const Field &f : fields)
  {
    put(out, std::uint32_t(f.name.size()));
    out.write(f.name.data(), f.name.size());
    put(out, f.type);
    put(out, f.count);
    out.write(f.bytes.data(), f.bytes.size());
  }
}



CheckpointReader::CheckpointReader(std::istream &in, const std::string &source)
    : source_name(source)
{
  std::uint64_t n = 0;
  read_value(in, n, source);
  if (n > (1u << 20))
    throw InputError("DEM checkpoint " + source + " is corrupt (" + std::to_string(n) + " fields)");
  for (std::uint64_t k = 0; k < n; ++k)
  {
    std::uint32_t length = 0;
    read_value(in, length, source);
    if (length > 4096)
      throw InputError("DEM checkpoint " + source + " is corrupt (field name length)");
    std::string name(length, '\0');
    in.read(name.data(), length);
    Field f;
    read_value(in, f.type, source);
    read_value(in, f.count, source);
    const std::size_t size = checkpoint::element_size(f.type);
    if (size == 0 || f.count > (std::uint64_t(1) << 40) / size)
      throw InputError("DEM checkpoint " + source + " is corrupt (field '" + name + "')");
    f.bytes.resize(f.count * size);
    in.read(f.bytes.data(), f.bytes.size());
    if (!in)
      throw InputError("DEM checkpoint " + source + " is truncated or corrupt (field '" + name +
                       "')");
    if (!fields.emplace(name, std::move(f)).second)
      throw InputError("DEM checkpoint " + source + " has the field '" + name + "' twice");
  }
}



bool CheckpointReader::has(const std::string &name) const
{
  return fields.count(name) > 0;
}



CheckpointReader::Field &CheckpointReader::find(const std::string     &name,
                                                const checkpoint::Type type)
{
  const auto it = fields.find(name);
  if (it == fields.end())
    throw InputError("DEM checkpoint " + source_name + " (version " +
                     std::to_string(checkpoint::version) + ") has no field '" + name +
                     "' (of type " + checkpoint::type_name(type) + ")");
  if (it->second.type != type)
    throw InputError("DEM checkpoint " + source_name + ": field '" + name + "' is of type " +
                     checkpoint::type_name(it->second.type) + ", expected " +
                     checkpoint::type_name(type));
  return it->second;
}



std::uint64_t CheckpointReader::count_of(const std::string &name, const checkpoint::Type type)
{
  return find(name, type).count;
}



void CheckpointReader::get_raw(const std::string     &name,
                               const checkpoint::Type type,
                               const std::uint64_t    count,
                               const bool             scalar,
                               void                  *data)
{
  Field &f = find(name, type);
  if (scalar && f.count != 1)
    throw InputError("DEM checkpoint " + source_name + ": field '" + name + "' has " +
                     std::to_string(f.count) + " elements, expected one");
  if (f.count != count)
    throw InputError("DEM checkpoint " + source_name + ": field '" + name + "' has " +
                     std::to_string(f.count) + " elements, expected " + std::to_string(count));
  std::memcpy(data, f.bytes.data(), f.bytes.size());
  f.read = true;
}



std::string CheckpointReader::get_text(const std::string &name)
{
  Field &f = find(name, checkpoint::Type::text);
  f.read   = true;
  return f.bytes;
}



void CheckpointReader::finish() const
{
  std::string unread;
  for (const auto &[name, f] : fields)
    if (!f.read)
      unread += (unread.empty() ? "'" : ", '") + name + "'";
  if (!unread.empty())
    throw InputError("DEM checkpoint " + source_name + " has fields this version of granflow " +
                     "does not know: " + unread + " (written by a newer version?)");
}
} // namespace granflow::dem
