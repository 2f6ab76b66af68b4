#pragma once

// The run driver of every cell x flow model (solve_split_bottom(), refine_split_bottom()).
#include "solver/run.h"
