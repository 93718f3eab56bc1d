#include "limbmatch/io/output_files.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <streambuf>
#include <cstring>
#include <stdexcept>

#include <boost/uuid/uuid_generators.hpp>
#include <boost/uuid/uuid_io.hpp>
#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include "limbmatch/io/json_input.hpp"

namespace limbmatch {

namespace {

std::string temporary_for(const std::string& path) {
  return path + ".tmp." + std::to_string(::getpid());
}

// fsync, then the rename that makes the file appear whole.
void commit(const std::string& tmp, const std::string& path) {
  bool ok = true;
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    ok = false;
  } else {
    ok = ::fsync(fd) == 0;
    ok = ::close(fd) == 0 && ok;
  }
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path);
  }
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = temporary_for(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + path);
  const char* p = content.data();
  std::size_t left = content.size();
  bool ok = true;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      ok = false;
      break;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  ok = ::fsync(fd) == 0 && ok;
  ok = ::close(fd) == 0 && ok;
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path);
  }
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  const std::string tmp = temporary_for(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + path);
    try {
      write(out);
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write " + path);
    }
  }
  commit(tmp, path);
}

namespace {

constexpr const char* kStagingPrefix = ".limbmatch-staging.";

// The pid a temporary's or a staging directory's name ends in after
// `marker`, or 0.
pid_t writer_pid(const std::string& name, const std::string& marker) {
  const std::size_t at = name.rfind(marker);
  if (at == std::string::npos) return 0;
  const std::string digits = name.substr(at + marker.size());
  if (digits.empty() || digits.size() > 9 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return 0;
  return static_cast<pid_t>(std::stol(digits));
}

// A writer that still runs (kill succeeds, or it may not be signalled) keeps
// its files.
bool writer_gone(pid_t pid) {
  return pid > 0 && pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH;
}

void fsync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// The CRC-32 of n more bytes after `crc` (0 before the first): zlib's
// (several bytes a step; Boost.CRC's byte-at-a-time table was ~8 % of a
// small run's CPU), fed in pieces its uInt length can hold.
std::uint32_t crc32_of(std::uint32_t crc, const char* p, std::size_t n) {
  uLong c = crc;
  while (n > 0) {
    const uInt piece = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    c = crc32(c, reinterpret_cast<const Bytef*>(p), piece);
    p += piece;
    n -= piece;
  }
  return static_cast<std::uint32_t>(c);
}

// A file written through a buffer, counting its bytes and their CRC-32, and
// polling a cancellation token every 1 MiB.
class StagedFile : public std::streambuf {
 public:
  StagedFile(const std::string& path, const Cancellation* cancel) : path_(path), cancel_(cancel) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    setp(buffer_, buffer_ + sizeof buffer_);
  }
  ~StagedFile() override {
    if (fd_ >= 0) ::close(fd_);
  }
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  // Flushes, syncs and closes; returns the file's manifest figures.
  void finish(ManifestEntry& entry) {
    drain();
    const bool ok = ::fsync(fd_) == 0;
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0 || !ok)
      throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
    entry.bytes = bytes_;
    entry.crc32 = crc_;
  }

 protected:
  int_type overflow(int_type c) override {
    drain();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }

 private:
  void drain() {
    const char* p = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    crc_ = crc32_of(crc_, p, left);
    bytes_ += left;
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    setp(buffer_, buffer_ + sizeof buffer_);
    if (bytes_ >= next_poll_) {
      next_poll_ = bytes_ + (std::uint64_t{1} << 20);
      if (cancelled(cancel_)) throw WriteCancelled();
    }
  }

  std::string path_;
  const Cancellation* cancel_;
  int fd_ = -1;
  char buffer_[1 << 16];
  std::uint64_t bytes_ = 0, next_poll_ = std::uint64_t{1} << 20;
  std::uint32_t crc_ = 0;
};

std::string crc_text(std::uint32_t crc) {
  char text[9];
  std::snprintf(text, sizeof text, "%08x", crc);
  return text;
}

// The manifest's entries, or nullopt when DIR has no readable manifest.
std::optional<Json> read_manifest(const std::string& dir) {
  std::ifstream in(std::filesystem::path(dir) / kManifestName, std::ios::binary);
  if (!in) return std::nullopt;
  try {
    return Json::parse(in);
  } catch (const Json::exception&) {
    return std::nullopt;
  }
}

}  // namespace

std::vector<std::string> remove_stale_temporaries(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> removed;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file(ec) && writer_gone(writer_pid(name, ".tmp."))) {
      if (fs::remove(e.path(), ec)) removed.push_back(e.path().string());
    } else if (e.is_directory(ec) && name.rfind(kStagingPrefix, 0) == 0 &&
               writer_gone(writer_pid(name, kStagingPrefix))) {
      if (fs::remove_all(e.path(), ec) > 0) removed.push_back(e.path().string());
    }
  }
  return removed;
}

std::string new_run_id() {
  static thread_local boost::uuids::random_generator generate;
  return boost::uuids::to_string(generate());
}

OutputSet::OutputSet(std::string dir, std::string run_id, const Cancellation* cancel)
    : dir_(std::move(dir)), run_id_(std::move(run_id)), cancel_(cancel) {
  namespace fs = std::filesystem;
  fs::create_directories(dir_);
  remove_stale_temporaries(dir_);
  staging_ = (fs::path(dir_) / (kStagingPrefix + std::to_string(::getpid()))).string();
  fs::remove_all(staging_);  // an earlier set of this process that was never published
  fs::create_directory(staging_);
}

OutputSet::~OutputSet() {
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);
}

void OutputSet::add(const std::string& name, const std::string& content) {
  add(name, [&content](std::ostream& os) { os.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

void OutputSet::add(const std::string& name, const std::function<void(std::ostream&)>& write) {
  if (published_) throw std::logic_error("OutputSet: add after publish");
  if (cancelled(cancel_)) throw WriteCancelled();
  const std::string path = (std::filesystem::path(staging_) / name).string();
  ManifestEntry entry{name, 0, 0};
  StagedFile file(path, cancel_);
  {
    // An exception of the streambuf's (a write error, a cancellation)
    // propagates as itself: the stream rethrows what its buffer threw.
    std::ostream os(&file);
    os.exceptions(std::ios::badbit);
    write(os);
    os.flush();
  }
  file.finish(entry);
  entries_.push_back(std::move(entry));
}

std::vector<std::string> OutputSet::publish(const std::function<bool(const std::string&)>& also_stale) {
  namespace fs = std::filesystem;
  if (published_) throw std::logic_error("OutputSet: published twice");
  if (cancelled(cancel_)) throw WriteCancelled();  // the last moment the previous set stays whole

  // The manifest is staged too, so publishing needs no disk space.
  Json manifest;
  manifest["limbmatch_manifest"] = kManifestFormatVersion;
  manifest["run_id"] = run_id_;
  manifest["files"] = Json::array();
  for (const ManifestEntry& e : entries_)
    manifest["files"].push_back({{"name", e.name}, {"bytes", e.bytes}, {"crc32", crc_text(e.crc32)}});
  const std::string staged_manifest = (fs::path(staging_) / kManifestName).string();
  {
    ManifestEntry ignored;
    StagedFile file(staged_manifest, nullptr);
    std::ostream os(&file);
    os << manifest.dump(2) << '\n';
    os.flush();
    file.finish(ignored);
  }
  fsync_directory(staging_);

  // The previous set's files, from its manifest.
  std::vector<std::string> previous;
  if (const auto old = read_manifest(dir_); old && old->contains("files") && (*old)["files"].is_array())
    for (const Json& f : (*old)["files"])
      if (f.contains("name") && f["name"].is_string()) previous.push_back(f["name"].get<std::string>());

  auto ours = [&](const std::string& name) {
    return name == kManifestName ||
           std::any_of(entries_.begin(), entries_.end(), [&](const ManifestEntry& e) { return e.name == name; });
  };
  // From here on the set is being replaced: no manifest until it is whole.
  std::error_code ec;
  fs::remove(fs::path(dir_) / kManifestName, ec);
  fsync_directory(dir_);
  std::vector<std::string> published;
  for (const ManifestEntry& e : entries_) {
    const fs::path to = fs::path(dir_) / e.name;
    fs::rename(fs::path(staging_) / e.name, to);
    published.push_back(to.string());
  }
  for (const std::string& name : previous)
    if (!ours(name) && name.find('/') == std::string::npos) fs::remove(fs::path(dir_) / name, ec);
  if (also_stale)
    for (const fs::directory_entry& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (entry.is_regular_file(ec) && !ours(name) && also_stale(name)) fs::remove(entry.path(), ec);
    }
  fsync_directory(dir_);
  const fs::path manifest_path = fs::path(dir_) / kManifestName;
  fs::rename(staged_manifest, manifest_path);
  fsync_directory(dir_);
  published.push_back(manifest_path.string());
  published_ = true;
  fs::remove_all(staging_, ec);
  return published;
}

void replace_in_output_set(const std::string& dir, const std::string& name, const std::string& content) {
  namespace fs = std::filesystem;
  std::optional<Json> manifest = read_manifest(dir);
  write_file_atomically((fs::path(dir) / name).string(), content);
  if (!manifest || !manifest->contains("files") || !(*manifest)["files"].is_array()) return;
  const std::uint32_t crc = crc32_of(0, content.data(), content.size());
  const Json entry = {{"name", name}, {"bytes", content.size()}, {"crc32", crc_text(crc)}};
  Json& files = (*manifest)["files"];
  const auto it = std::find_if(files.begin(), files.end(),
                               [&](const Json& f) { return f.value("name", std::string()) == name; });
  if (it != files.end())
    *it = entry;
  else
    files.push_back(entry);
  write_file_atomically((fs::path(dir) / kManifestName).string(), manifest->dump(2) + "\n");
}

std::vector<std::string> check_output_set(const std::string& dir, std::string* run_id) {
  namespace fs = std::filesystem;
  const auto manifest = read_manifest(dir);
  if (!manifest) return {"no readable " + std::string(kManifestName) + " in " + dir};
  std::vector<std::string> problems;
  const Json& m = *manifest;
  if (run_id) *run_id = m.value("run_id", std::string());
  if (!m.contains("files") || !m["files"].is_array()) return {"the manifest lists no files"};
  for (const Json& f : m["files"]) {
    const std::string name = f.value("name", std::string());
    std::ifstream in(fs::path(dir) / name, std::ios::binary);
    if (name.empty() || !in) {
      problems.push_back(name + ": missing");
      continue;
    }
    std::uint32_t crc = 0;
    std::uint64_t bytes = 0;
    char buffer[1 << 16];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
      crc = crc32_of(crc, buffer, static_cast<std::size_t>(in.gcount()));
      bytes += static_cast<std::uint64_t>(in.gcount());
    }
    if (bytes != f.value("bytes", std::uint64_t{0}) || crc_text(crc) != f.value("crc32", std::string()))
      problems.push_back(name + ": differs from the manifest (another run's file)");
  }
  return problems;
}

}  // namespace limbmatch
