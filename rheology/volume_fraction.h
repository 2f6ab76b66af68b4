#pragma once

#include "rheology/material.h"

namespace granflow::rheology
{
/**
 * @brief Coefficients of the volume-fraction closure (Eq. 3.4, Table 3.2).
 */
struct VolumeFractionCoefficients
{
  double phi_o     = 0.65; ///< critical volume fraction
  double I_c       = 0.85; ///< dilation inertial number (f_I = 1 - I/I_c)
  double p_c_star  = 0.33; ///< compaction pressure (f_p = 1 + p_rep*/p_c*)
  double Bo_c      = 729;  ///< limiting Bond number (f_c = 1 - (Bo/Bo_c)^alpha_phi)   (Eq. 3.3)
  double alpha_phi = 0.57; ///< Bond exponent                                        (Eq. 3.3)
};



/**
 * @brief Volume fraction, its three factors and its partial derivatives.
 */
struct VolumeFractionResult
{
  double phi          = 0.0;
  double f_I          = 1.0; ///< 1 - I/I_c
  double f_p          = 1.0; ///< 1 + (1 + Bo) p*/p_c*   (Eq. 3.2, repulsive pressure)
  double f_c          = 1.0; ///< 1 - (Bo/Bo_c)^alpha_phi
  double dphi_dI      = 0.0;
  double dphi_dp_star = 0.0;
  double dphi_dBo     = 0.0;
};



/**
 * @brief phi(I, p*, Bo) = phi_o (1 - I/I_c) (1 + (1+Bo) p* / p_c*) (1 - (Bo/Bo_c)^alpha_phi)
 * (Eq. 3.4). For Bo = 0 it is Eq. 2.23. The first-order factors are only meaningful for
 * I < I_c and Bo < Bo_c; the result is not clipped (callers decide).
 */
VolumeFractionResult volume_fraction(const VolumeFractionCoefficients &coefficients,
                                     const DimensionlessNumbers       &numbers);
} // namespace granflow::rheology
