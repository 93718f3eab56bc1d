// Placeholder: `limbmatch simulate` is not part of this build yet.
#include "commands.hpp"

namespace limbmatch::cli {

void add_simulate(CLI::App&, Action&) {}

}  // namespace limbmatch::cli
