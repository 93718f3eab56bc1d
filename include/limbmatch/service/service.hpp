// `limbmatch serve`: the design pipeline (app/run.hpp) as an HTTP service
// (README "Service", schema/openapi.json). Jobs are queued and run by a fixed
// number of job threads, each in a tbb::task_arena of its share of the
// cores; their records live in SQLite (job_store.hpp) and their results
// under DATA/jobs/ID/, written by run_job as one set. Small work (coeffs,
// modes, simulate, validate) is answered synchronously.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

namespace limbmatch::service {

struct ServiceOptions {
  std::string data_dir;            // required: records and results
  std::string host = "127.0.0.1";
  int port = 8080;                 // 0 = any free port (Service::port() tells)
  int max_running = 2;             // jobs run at once
  std::size_t max_queue = 64;      // jobs waiting; more are refused with 429
  std::size_t max_body_bytes = std::size_t{8} << 20;
  std::uint64_t max_points = 1'000'000'000'000;  // a job's grid may not exceed this (422)
  std::string token;               // non-empty: every request needs "Bearer <token>"
  bool quiet = false;              // no access log
  std::ostream* log = nullptr;     // access log and notices (null = std::cerr)
};

// Whether `host` is a loopback address (127.0.0.0/8, ::1, localhost).
bool is_loopback(const std::string& host);

// Compares two secrets in time that depends on their lengths only.
bool constant_time_equal(const std::string& a, const std::string& b);

class Service {
 public:
  // Opens the data directory (records left running by a killed service are
  // marked interrupted, queued ones are queued again) and binds the port.
  // Throws std::runtime_error when it cannot; std::invalid_argument for
  // options that make no sense (a non-loopback host without a token).
  explicit Service(ServiceOptions options);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  int port() const;  // the bound port

  // Serves until stop(); then running jobs are cancelled and marked
  // interrupted (queued ones stay queued for the next start). Returns false
  // when some connection thread did not end in time: the process should
  // then exit without destroying the service.
  bool run();

  // Stops accepting and ends run(). Any thread (not a signal handler).
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace limbmatch::service
