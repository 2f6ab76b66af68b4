#pragma once

namespace granflow::dem
{
/** @brief A small 3-vector with the arithmetic the contact laws need. */
struct V3
{
  double x = 0, y = 0, z = 0;
};
inline V3 operator+(const V3 &a, const V3 &b)
{
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3 operator-(const V3 &a, const V3 &b)
{
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline V3 operator*(const double s, const V3 &a)
{
  return {s * a.x, s * a.y, s * a.z};
}
inline V3 &operator+=(V3 &a, const V3 &b)
{
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
inline V3 &operator-=(V3 &a, const V3 &b)
{
  a.x -= b.x;
  a.y -= b.y;
  a.z -= b.z;
  return a;
}
inline double dot(const V3 &a, const V3 &b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline V3 cross(const V3 &a, const V3 &b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
} // namespace granflow::dem
