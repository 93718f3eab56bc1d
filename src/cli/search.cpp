// Placeholder: `limbmatch search` is not part of this build yet.
#include "commands.hpp"

namespace limbmatch::cli {

void add_search(CLI::App&, Action&) {}

}  // namespace limbmatch::cli
