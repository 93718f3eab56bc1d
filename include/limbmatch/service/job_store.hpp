// The service's job records: one SQLite database in the data directory
// (WAL mode, synchronous=FULL), one transaction per state change, so that a
// job accepted with 202 survives `kill -9` and a power cut. (The one commit
// not synced is queued -> running: a power cut may take a job back to
// queued, to run again.) A job's results
// are files beside it (DATA/jobs/ID/, written by run_job as one set); the
// record says where its life stands.
//
//   queued -> running -> done | failed | cancelled | interrupted
//   queued -> cancelled
//
// On open, the records a killed service left `running` become `interrupted`
// (their results, if any, are never taken for done).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace limbmatch::service {

enum class JobStatus { queued, running, done, failed, cancelled, interrupted };

const char* to_string(JobStatus s);
std::optional<JobStatus> parse_job_status(const std::string& text);
bool is_final(JobStatus s);

struct JobRecord {
  std::int64_t seq = 0;    // insertion order (newest = largest)
  std::string id;          // random, 32 hex digits
  JobStatus status = JobStatus::queued;
  std::string job;         // the submitted job document, as sent
  bool force = false;      // run even a grid above the job's search.max_points
  double created = 0.0;    // Unix time [s]
  double started = 0.0;    // 0 = not yet
  double finished = 0.0;   // 0 = not yet
  std::string error;       // JSON text of the error object, "" when none
  std::string summary;     // JSON text: phases, threads, run id, files ("" before)
};

class JobStore {
 public:
  // Opens (creating) DIR/jobs.sqlite; marks left-over running jobs interrupted.
  explicit JobStore(const std::string& data_dir);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  // How many records opening turned from running to interrupted.
  std::size_t interrupted_on_open() const { return interrupted_on_open_; }

  void insert(JobRecord& record);  // sets record.seq
  // A state change, one transaction: status, and the fields that go with it.
  // set_running's commit is not synced (see above).
  void set_running(const std::string& id, double started);
  void set_final(const std::string& id, JobStatus status, double finished,
                 const std::string& error, const std::string& summary);

  std::optional<JobRecord> get(const std::string& id) const;
  // Newest first; `before` = only seq < before (0 = from the newest).
  std::vector<JobRecord> list(std::optional<JobStatus> status, std::size_t limit,
                              std::int64_t before) const;
  // The queued jobs, oldest first (to run after a restart).
  std::vector<JobRecord> queued() const;

 private:
  struct Db;
  std::unique_ptr<Db> db_;
  mutable std::mutex mutex_;
  std::size_t interrupted_on_open_ = 0;
};

}  // namespace limbmatch::service
