#pragma once

#include "core/liquid_front.h"

namespace granflow::migration
{
/** @brief The front of Eq. 6.2 as `granflow migrate` reports it: the core definition. */
using FrontSide = granflow::LiquidFrontSide;
using FrontRow  = granflow::LiquidFrontRow;
using granflow::liquid_front;
} // namespace granflow::migration
