// Writing results safely: every file appears whole or not at all, and a set
// of files (one run's results) is published together, so a reader never
// takes files of two runs for one set.
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "limbmatch/core/cancellation.hpp"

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

// Removes the temporaries (`NAME.tmp.PID`) and staging directories
// (`.limbmatch-staging.PID`) that a writer killed before its rename left in
// `dir`: those whose process no longer runs. Returns the paths removed.
std::vector<std::string> remove_stale_temporaries(const std::string& dir);

// Thrown by OutputSet when its cancellation token is requested while files
// are still being staged: nothing was published.
struct WriteCancelled : std::runtime_error {
  WriteCancelled() : std::runtime_error("interrupted while writing: nothing was published") {}
};

inline constexpr const char* kManifestName = "manifest.json";
inline constexpr int kManifestFormatVersion = 1;

// One file of a published set, as its manifest names it.
struct ManifestEntry {
  std::string name;          // file name inside the set's directory
  std::uint64_t bytes = 0;
  std::uint32_t crc32 = 0;   // CRC-32 (IEEE 802.3) of the whole file
};

// The files of one run, published into a directory together:
//  1. each file is written into a staging directory inside it
//     (`DIR/.limbmatch-staging.PID`) and flushed to disk; cancellation is
//     polled every 1 MiB and between files (WriteCancelled: the staging
//     directory is removed and DIR keeps the previous set untouched);
//  2. publish() removes the previous set's manifest, renames every staged
//     file into DIR, removes the previous set's files this one does not
//     replace, and renames the new manifest (`DIR/manifest.json`: run id,
//     every file with its size and CRC-32) into place last.
// publish() itself does not poll the token: it is a handful of renames, and
// once begun it completes the set. A reader that finds no manifest, or a
// file that differs from it, is looking at a set being replaced or at one
// whose writer was killed while publishing (check_output_set()).
class OutputSet {
 public:
  // Creates `dir` if missing and removes what killed writers left in it.
  OutputSet(std::string dir, std::string run_id, const Cancellation* cancel = nullptr);
  ~OutputSet();  // an unpublished set's staging directory is removed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  void add(const std::string& name, const std::string& content);
  void add(const std::string& name, const std::function<void(std::ostream&)>& write);

  // Publishes the staged files. `also_stale` names files in DIR that an
  // earlier set (one without a manifest) may have left and that are removed
  // unless this set has them. Returns the published paths, manifest last.
  std::vector<std::string> publish(const std::function<bool(const std::string&)>& also_stale = {});

  const std::string& run_id() const { return run_id_; }

 private:
  std::string dir_, staging_, run_id_;
  const Cancellation* cancel_;
  std::vector<ManifestEntry> entries_;
  bool published_ = false;
};

// A fresh run id (a random UUID).
std::string new_run_id();

// Replaces one file of the set published in `dir` (a report rebuilt from the
// set's other files): writes it atomically, then the manifest with the
// file's new size and CRC-32 (the entry added if the manifest lacks it).
// Without a manifest in `dir` only the file is written. Throws
// std::runtime_error naming what cannot be written.
void replace_in_output_set(const std::string& dir, const std::string& name, const std::string& content);

// Reads DIR's manifest and checks every file it names against its size and
// CRC-32. Returns the problems found (empty: DIR holds one whole set); an
// absent manifest is one problem. `run_id` receives the manifest's run id.
std::vector<std::string> check_output_set(const std::string& dir, std::string* run_id = nullptr);

}  // namespace limbmatch
