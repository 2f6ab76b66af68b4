#include "dem_calibration/calibration/liquid_front.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granflow::calibration
{
namespace
{
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// One side: distances s from the centre (increasing) and values q.
LiquidFrontSide side_front(const std::vector<double> &s, const std::vector<double> &q, double Q_0)
{
  // a uniform field evaluated with round-off is not a front
  const double    threshold = Q_0 + 1e-9 * std::abs(Q_0);
  LiquidFrontSide side{nan, nan};
  if (s.size() < 2)
    return side;
  double moment = 0.0, area = 0.0;
  for (std::size_t k = 0; k + 1 < s.size(); ++k)
  {
    const double qa = std::max(q[k] - threshold, 0.0), qb = std::max(q[k + 1] - threshold, 0.0);
    const double h = s[k + 1] - s[k];
    area += 0.5 * h * (qa + qb);
    moment += 0.5 * h * (s[k] * qa + s[k + 1] * qb);
  }
  if (area > 0.0)
    side.centroid = moment / area; // Eq. 6.2

  const std::size_t k = std::max_element(q.begin(), q.end()) - q.begin();
  if (!(q[k] > threshold))
    return side;
  side.peak = s[k];
  if (k > 0 && k + 1 < s.size())
  {
    // vertex of the parabola through the three samples around the maximum
    const double x0 = s[k - 1], x1 = s[k], x2 = s[k + 1];
    const double y0 = q[k - 1], y1 = q[k], y2 = q[k + 1];
    const double den = (x0 - x1) * (x0 - x2) * (x1 - x2);
    const double a   = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den;
    const double b   = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den;
    if (a < 0.0)
      side.peak = std::clamp(-b / (2.0 * a), x0, x2);
  }
  return side;
}
} // namespace



LiquidFrontRow liquid_front_eq62(const std::vector<double> &x,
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
  const std::size_t j = std::lower_bound(x.begin(), x.end(), centre) - x.begin();
  double            Q_centre;
  if (j == 0 || j == x.size())
    Q_centre = j == 0 ? Q.front() : Q.back();
  else
    Q_centre = Q[j - 1] + (centre - x[j - 1]) / (x[j] - x[j - 1]) * (Q[j] - Q[j - 1]);

  std::vector<double> s{0.0}, q{Q_centre};
  for (std::size_t k = j; k < x.size(); ++k)
    if (x[k] > centre)
    {
      s.push_back(x[k] - centre);
      q.push_back(Q[k]);
    }
  row.right = side_front(s, q, Q_0);
  s         = {0.0};
  q         = {Q_centre};
  for (std::size_t k = j; k-- > 0;)
    if (x[k] < centre)
    {
      s.push_back(centre - x[k]);
      q.push_back(Q[k]);
    }
  row.left = side_front(s, q, Q_0);
  return row;
}
} // namespace granflow::calibration
