#include "dem_calibration/ptv/tracking.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

namespace granflow::ptv
{
namespace
{
// Bucket grid of cell size = search radius: all neighbours of a point lie in its 3 x 3 cells.
class NeighbourGrid
{
public:
  NeighbourGrid(const std::vector<Detection>   &detections,
                const std::vector<std::size_t> &members,
                double                          radius)
      : detections(detections)
      , radius(radius)
  {
    for (const auto m : members)
      cells[key(cell(detections[m].x), cell(detections[m].y))].push_back(m);
  }

  // Detections within radius of (x, y); stops counting at 2 (only uniqueness matters).
  std::size_t neighbours(double x, double y, std::size_t &first) const
  {
    std::size_t    count = 0;
    const long int cx = cell(x), cy = cell(y);
    for (long int i = cx - 1; i <= cx + 1; ++i)
      for (long int j = cy - 1; j <= cy + 1; ++j)
      {
        const auto it = cells.find(key(i, j));
        if (it == cells.end())
          continue;
        for (const auto m : it->second)
        {
          const double dx = detections[m].x - x, dy = detections[m].y - y;
          if (dx * dx + dy * dy <= radius * radius)
          {
            if (count == 0)
              first = m;
            if (++count == 2)
              return count;
          }
        }
      }
    return count;
  }

private:
  long int            cell(double v) const { return static_cast<long int>(std::floor(v / radius)); }
  static std::int64_t key(long int i, long int j)
  {
    return (static_cast<std::int64_t>(i) << 32) ^ (static_cast<std::int64_t>(j) & 0xffffffff);
  }

  const std::vector<Detection>                              &detections;
  double                                                     radius;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells;
};
} // namespace



std::vector<Track> link_tracks(const std::vector<Detection> &detections,
                               const double                  max_displacement,
                               const std::size_t             min_length)
{
  if (!(max_displacement > 0.0))
    throw std::invalid_argument("link_tracks: max_displacement must be > 0");

  // Detection indices grouped by frame, frames ascending.
  std::vector<std::size_t> order(detections.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  std::stable_sort(order.begin(),
                   order.end(),
                   [&](std::size_t a, std::size_t b)
                   { return detections[a].frame < detections[b].frame; });
  std::vector<std::vector<std::size_t>> frames;
  std::vector<int>                      frame_number;
  for (const auto i : order)
  {
    if (frames.empty() || detections[i].frame != frame_number.back())
    {
      frames.emplace_back();
      frame_number.push_back(detections[i].frame);
    }
    frames.back().push_back(i);
  }

  std::vector<Track>                           tracks;
  std::unordered_map<std::size_t, std::size_t> track_of; // detection of current frame -> track
  auto                                         start_track = [&](std::size_t d)
  {
    Track t;
    t.first_frame = detections[d].frame;
    t.positions.push_back({detections[d].x, detections[d].y});
    t.detections.push_back(d);
    tracks.push_back(std::move(t));
    return tracks.size() - 1;
  };

  for (std::size_t f = 0; f < frames.size(); ++f)
  {
    std::unordered_map<std::size_t, std::size_t> next_track_of;
    const bool consecutive = f > 0 && frame_number[f] == frame_number[f - 1] + 1;
    if (consecutive)
    {
      const NeighbourGrid previous(detections, frames[f - 1], max_displacement);
      const NeighbourGrid current(detections, frames[f], max_displacement);
      for (const auto i : frames[f - 1])
      {
        std::size_t j = 0, back = 0;
        if (current.neighbours(detections[i].x, detections[i].y, j) != 1)
          continue;
        if (previous.neighbours(detections[j].x, detections[j].y, back) != 1 || back != i)
          continue;
        const auto t = track_of.at(i);
        tracks[t].positions.push_back({detections[j].x, detections[j].y});
        tracks[t].detections.push_back(j);
        next_track_of[j] = t;
      }
    }
    for (const auto j : frames[f])
      if (next_track_of.count(j) == 0)
        next_track_of[j] = start_track(j);
    track_of = std::move(next_track_of);
  }

  std::vector<Track> kept;
  for (auto &t : tracks)
    if (t.length() >= std::max<std::size_t>(min_length, 2))
      kept.push_back(std::move(t));
  std::stable_sort(kept.begin(),
                   kept.end(),
                   [](const Track &a, const Track &b) { return a.first_frame < b.first_frame; });
  return kept;
}



std::vector<VelocitySample> velocity_samples(const std::vector<Track> &tracks,
                                             const ImageScale         &scale,
                                             const double              frame_rate,
                                             const std::size_t         step)
{
  if (step < 1)
    throw std::invalid_argument("velocity_samples: step must be >= 1");
  const double                factor = frame_rate / (2.0 * static_cast<double>(step));
  std::vector<VelocitySample> samples;
  for (std::size_t t = 0; t < tracks.size(); ++t)
  {
    const auto &p = tracks[t].positions;
    for (std::size_t n = step; n + step < p.size(); ++n)
    {
      const Vec2 d =
          scale.to_physical({p[n + step][0] - p[n - step][0], p[n + step][1] - p[n - step][1]});
      samples.push_back({scale.to_physical(p[n]), {factor * d[0], factor * d[1]}, t});
    }
  }
  return samples;
}
} // namespace granflow::ptv
