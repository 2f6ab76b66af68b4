#include "core/liquid_front.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granflow
{
namespace
{
constexpr double nan = std::numeric_limits<double>::quiet_NaN();



// One side: distances s (increasing from the centre) and values q.
LiquidFrontSide
one_side(const std::vector<double> &s, const std::vector<double> &q, const double Q_0)
{
  // Q_0 plus round-off (an evaluated uniform field is Q_0 (1 +- 1e-16)) is not a front.
  const double    threshold = Q_0 + 1e-9 * std::abs(Q_0);
  LiquidFrontSide side{nan, nan};
  if (s.size() < 2)
    return side;
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k + 1 < s.size(); ++k)
  {
    const double a = std::max(q[k] - threshold, 0.0), b = std::max(q[k + 1] - threshold, 0.0);
    const double h = s[k + 1] - s[k];
    den += 0.5 * h * (a + b);
    num += 0.5 * h * (s[k] * a + s[k + 1] * b);
  }
  if (den > 0.0)
    side.centroid = num / den;

  const auto   it = std::max_element(q.begin(), q.end());
  const size_t k  = static_cast<std::size_t>(it - q.begin());
  if (!(*it > threshold))
    return side;
  side.peak = s[k];
  if (k > 0 && k + 1 < s.size())
  {
    // Vertex of the parabola through three neighbouring samples (any spacing).
    const double x0 = s[k - 1], x1 = s[k], x2 = s[k + 1];
    const double y0 = q[k - 1], y1 = q[k], y2 = q[k + 1];
    const double d = (x0 - x1) * (x0 - x2) * (x1 - x2);
    const double A = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
    const double B = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
    if (A < 0.0)
      side.peak = std::clamp(-B / (2.0 * A), x0, x2);
  }
  return side;
}
} // namespace



LiquidFrontRow liquid_front(const std::vector<double> &x,
                            const std::vector<double> &Q,
                            const double               centre,
                            const double               Q_0)
{
  LiquidFrontRow row;
  row.Q_max = Q.empty() ? nan : *std::max_element(Q.begin(), Q.end());
  row.Q_min = Q.empty() ? nan : *std::min_element(Q.begin(), Q.end());
  if (Q.empty())
  {
    row.left = row.right = {nan, nan};
    return row;
  }

  // Each side starts at the centre, with Q there interpolated from the samples.
  const auto   upper = std::lower_bound(x.begin(), x.end(), centre);
  const size_t j     = static_cast<std::size_t>(upper - x.begin());
  double       Q_c   = nan;
  if (j == 0 || j == x.size())
    Q_c = j == 0 ? Q.front() : Q.back();
  else
  {
    const double t = (centre - x[j - 1]) / (x[j] - x[j - 1]);
    Q_c            = Q[j - 1] + t * (Q[j] - Q[j - 1]);
  }

  std::vector<double> s{0.0}, q{Q_c};
  for (std::size_t k = j; k < x.size(); ++k)
    if (x[k] > centre)
    {
      s.push_back(x[k] - centre);
      q.push_back(Q[k]);
    }
  row.right = one_side(s, q, Q_0);

  s = {0.0};
  q = {Q_c};
  for (std::size_t k = j; k-- > 0;)
    if (x[k] < centre)
    {
      s.push_back(centre - x[k]);
      q.push_back(Q[k]);
    }
  row.left = one_side(s, q, Q_0);
  return row;
}
} // namespace granflow
