#pragma once

// The friction laws of the generalized local rheology: the interface (FrictionLaw, its
// coefficients and result), the registry that selects a law by name, and the built-in laws,
// one file each under rheology/friction_laws/. A new built-in law is a new file there, one line
// in the table of friction_law_registry.cc and its source in CMakeLists.txt; a law defined
// outside the library registers itself with a FrictionLawRegistration object.
#include "rheology/friction_law_interface.h"
#include "rheology/friction_law_registry.h"
#include "rheology/friction_laws/constant.h"
#include "rheology/friction_laws/generalized.h"
#include "rheology/friction_laws/mu_i.h"
