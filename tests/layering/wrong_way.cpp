// Compiled with the simulation layer's include path: the search layer sits
// beside it, not below, so this include must not be found.
#include "limbmatch/search/search.hpp"
