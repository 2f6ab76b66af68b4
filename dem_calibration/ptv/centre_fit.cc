#include "dem_calibration/ptv/centre_fit.h"

#include "core/input_error.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace granflow::ptv
{
RotationCentre fit_rotation_centre(const std::vector<Vec2> &positions,
                                   const std::vector<Vec2> &velocities)
{
  const std::size_t n = positions.size();
  if (n < 3 || velocities.size() != n)
    throw ComputationError("Centre of rotation (Eq. 7.2): " + std::to_string(n) +
                           " velocity samples, at least 3 needed; check 'Linking/Maximum "
                           "displacement' and 'Linking/Minimum track length'.");

  // (r_i - r_c) . v_i = r_i . v_i - v_i . r_c: rows v_i^T, right-hand side r_i . v_i (Eq. 7.2).
  gsl_matrix *V    = gsl_matrix_alloc(n, 2);
  gsl_vector *b    = gsl_vector_alloc(n);
  gsl_vector *c    = gsl_vector_alloc(2);
  gsl_matrix *cov  = gsl_matrix_alloc(2, 2);
  double      chi2 = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    gsl_matrix_set(V, i, 0, velocities[i][0]);
    gsl_matrix_set(V, i, 1, velocities[i][1]);
    gsl_vector_set(b, i, positions[i][0] * velocities[i][0] + positions[i][1] * velocities[i][1]);
  }
  gsl_error_handler_t           *old_handler = gsl_set_error_handler_off();
  gsl_multifit_linear_workspace *work        = gsl_multifit_linear_alloc(n, 2);
  std::size_t                    rank        = 0;
  // Singular values below 1e-10 of the largest are dropped: parallel chords leave r_c undefined.
  const int status = gsl_multifit_linear_tsvd(V, b, 1e-10, c, cov, &chi2, &rank, work);
  gsl_multifit_linear_free(work);
  gsl_set_error_handler(old_handler);

  RotationCentre result;
  result.centre       = {gsl_vector_get(c, 0), gsl_vector_get(c, 1)};
  result.n_samples    = n;
  result.rms_residual = std::sqrt(chi2 / static_cast<double>(n));
  // Heteroscedasticity-robust (HC1 sandwich) covariance: the residual of chord i scales with
  // its distance from the centre and its length, so the plain s^2 (V^T V)^-1 would misstate
  // the errors. cov = n/(n-2) (V^T V)^-1 [sum e_i^2 v_i v_i^T] (V^T V)^-1.
  double A[2][2] = {{0, 0}, {0, 0}}, B[2][2] = {{0, 0}, {0, 0}};
  for (std::size_t i = 0; i < n; ++i)
  {
    const double *v = velocities[i].c;
    const double  e =
        (positions[i][0] - result.centre[0]) * v[0] + (positions[i][1] - result.centre[1]) * v[1];
    for (int a = 0; a < 2; ++a)
      for (int b2 = 0; b2 < 2; ++b2)
      {
        A[a][b2] += v[a] * v[b2];
        B[a][b2] += e * e * v[a] * v[b2];
      }
  }
  const double det          = A[0][0] * A[1][1] - A[0][1] * A[1][0];
  const double Ai[2][2]     = {{A[1][1] / det, -A[0][1] / det}, {-A[1][0] / det, A[0][0] / det}};
  double       cov_hc[2][2] = {{0, 0}, {0, 0}};
  for (int a = 0; a < 2; ++a)
    for (int b2 = 0; b2 < 2; ++b2)
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l)
          cov_hc[a][b2] += Ai[a][k] * B[k][l] * Ai[l][b2];
  const double hc1      = static_cast<double>(n) / static_cast<double>(n - 2);
  result.standard_error = {std::sqrt(hc1 * cov_hc[0][0]), std::sqrt(hc1 * cov_hc[1][1])};
  gsl_matrix_free(V);
  gsl_vector_free(b);
  gsl_vector_free(c);
  gsl_matrix_free(cov);
  if (status != GSL_SUCCESS || rank < 2 || !std::isfinite(result.centre[0]) ||
      !std::isfinite(result.centre[1]))
    throw ComputationError("Centre of rotation (Eq. 7.2): the tracer velocities do not fix a "
                           "centre (all parallel?); give it with 'Centre of rotation/Method = "
                           "given'.");
  return result;
}



RotationCentre fit_rotation_centre(const std::vector<Track> &tracks,
                                   const ImageScale         &scale,
                                   const double              frame_rate,
                                   const std::size_t         segment_frames)
{
  std::vector<Vec2> positions, velocities;
  const std::size_t seg       = std::max<std::size_t>(segment_frames, 2);
  auto              add_chord = [&](const Track &t, std::size_t a, std::size_t b)
  {
    const Vec2   pa = scale.to_physical(t.positions[a]), pb = scale.to_physical(t.positions[b]);
    const double duration = static_cast<double>(b - a) / frame_rate;
    positions.push_back({0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])});
    velocities.push_back({(pb[0] - pa[0]) / duration, (pb[1] - pa[1]) / duration});
  };
  for (const auto &t : tracks)
  {
    const std::size_t L = t.length();
    if (L < 2)
      continue;
    if (L <= seg)
    {
      add_chord(t, 0, L - 1);
      continue;
    }
    std::size_t s = 0;
    for (; s + seg <= L; s += seg)
      add_chord(t, s, s + seg - 1);
    // A tail of at least half a segment is a chord of its own; shorter tails are noise.
    if (L - s >= std::max<std::size_t>(2, seg / 2))
      add_chord(t, s, L - 1);
  }
  return fit_rotation_centre(positions, velocities);
}
} // namespace granflow::ptv
