// Placeholder: `limbmatch run` is not part of this build yet.
#include "commands.hpp"

namespace limbmatch::cli {

void add_run(CLI::App&, Action&) {}

}  // namespace limbmatch::cli
