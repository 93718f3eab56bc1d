// Writing results safely: every file appears whole or not at all.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace limbmatch {

// Writes `content` to `path` through a temporary file in the same directory
// and an atomic rename. Throws std::runtime_error naming the file on failure
// (the temporary is removed).
void write_file_atomically(const std::string& path, const std::string& content);

// The same, the content streamed by `write` (which may throw: the temporary
// is removed and the exception propagates), so a large document is never
// held whole in memory.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write);

// Removes the temporaries (`NAME.tmp.PID`) that a writer killed before its
// rename left in `dir`: those whose process no longer runs. Returns the
// files removed.
std::vector<std::string> remove_stale_temporaries(const std::string& dir);

}  // namespace limbmatch
