#include "dem_calibration/ptv/synthetic.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace granflow::ptv
{
namespace
{
// Portable deviates: std::mt19937_64's sequence is fixed by the standard, the library's
// distributions are not.
class Random
{
public:
  explicit Random(std::uint64_t seed)
      : engine(seed)
  {
  }
  double uniform() { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }
  double normal()
  {
    // Box-Muller; 1 - u avoids log(0).
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
  }

private:
  std::mt19937_64 engine;
};
} // namespace



SyntheticData generate_synthetic_detections(const SyntheticSpec &spec)
{
  if (!(spec.ring_spacing > 0.0) || spec.tracers_per_ring < 1 || spec.n_frames < 1 ||
      !(spec.frame_rate > 0.0) || !(spec.pixel_size > 0.0) || !(spec.r_max > spec.r_min))
    throw std::invalid_argument("generate_synthetic_detections: invalid specification");

  Random     random(spec.seed);
  ImageScale scale{spec.pixel_size, spec.y_axis_down};
  const Vec2 centre = scale.to_physical(spec.centre_px);

  struct Tracer
  {
    double r, theta0, angular_velocity;
  };
  std::vector<Tracer> tracers;
  for (int k = 0;; ++k)
  {
    const double r = spec.r_min + (k + 0.5) * spec.ring_spacing;
    if (r > spec.r_max)
      break;
    const double phase = 2.0 * M_PI * random.uniform();
    // Counterclockwise in the physical frame: 2 pi f omega(r) (Eq. 7.6).
    const double Omega = 2.0 * M_PI * spec.rotation_frequency * spec.band(r);
    for (int m = 0; m < spec.tracers_per_ring; ++m)
      tracers.push_back({r, phase + 2.0 * M_PI * m / spec.tracers_per_ring, Omega});
  }

  SyntheticData data;
  for (int frame = 0; frame < spec.n_frames; ++frame)
  {
    const double t = frame / spec.frame_rate;
    for (std::size_t id = 0; id < tracers.size(); ++id)
    {
      const auto  &tr    = tracers[id];
      const double theta = tr.theta0 + tr.angular_velocity * t;
      const Vec2   p_px =
          scale.to_image({centre[0] + tr.r * std::cos(theta), centre[1] + tr.r * std::sin(theta)});
      // Draw every deviate whether or not the tracer is seen, so the sequence (and with it the
      // data set) does not depend on the camera window.
      const double nx = random.normal(), ny = random.normal(), miss = random.uniform();
      if (p_px[0] < 0.0 || p_px[1] < 0.0 || p_px[0] >= spec.image_size_px[0] ||
          p_px[1] >= spec.image_size_px[1] || miss < spec.miss_probability)
        continue;
      Detection d;
      d.frame     = frame;
      d.x         = p_px[0] + spec.position_noise * nx;
      d.y         = p_px[1] + spec.position_noise * ny;
      d.intensity = 1.0;
      data.detections.push_back(d);
      data.tracer_id.push_back(static_cast<int>(id));
    }
  }
  return data;
}
} // namespace granflow::ptv
