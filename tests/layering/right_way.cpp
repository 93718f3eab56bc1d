// Compiled with the simulation layer's include path: the dynamics and model
// layers lie below it.
#include "limbmatch/dynamics/dynamics.hpp"
#include "limbmatch/model/limb.hpp"
#include "limbmatch/sim/simulate.hpp"
