// `limbmatch serve --data DIR ...`: the solver service (service/service.hpp),
// the options and the action of the program limbmatch-serve (serve_main.cpp),
// which `limbmatch serve` runs (serve_exec.cpp). SIGINT and SIGTERM stop it:
// no new requests, running jobs cancelled and marked interrupted, exit 0.
#include <malloc.h>
#include <pthread.h>
#include <signal.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "limbmatch/service/service.hpp"

namespace limbmatch::cli {

namespace {

std::string read_token(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, {{"", "cannot open the token file"}});
  std::stringstream s;
  s << in.rdbuf();
  std::string token = s.str();
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r' || token.back() == ' '))
    token.pop_back();
  if (token.empty()) throw InputError(file, {{"", "the token file is empty"}});
  return token;
}

}  // namespace

void configure_serve(CLI::App& cmd, Action& action) {
  struct Args {
    service::ServiceOptions options;
    std::string token_file;
  };
  auto args = std::make_shared<Args>();
  auto& o = args->options;
  cmd.add_option("--data", o.data_dir, "data directory: job records and results (created)")
      ->required();
  cmd.add_option("--host", o.host, "address to bind (beyond loopback needs --token-file)")
      ->capture_default_str();
  cmd.add_option("--port", o.port, "port, 0 = any free one (printed on stderr)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd.add_option("--max-running", o.max_running, "jobs run at once, each on its share of the cores")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  cmd.add_option("--max-queue", o.max_queue, "jobs waiting at most; more get 429")
      ->capture_default_str();
  cmd.add_option("--max-body-bytes", o.max_body_bytes, "largest request body; larger get 413")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{64} << 20));
  auto max_points = std::make_shared<double>(static_cast<double>(o.max_points));
  cmd.add_option("--max-points", *max_points, "largest grid a job may search; larger get 422")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1.8e19));
  cmd.add_option("--token-file", args->token_file,
                  "file holding the token every request must give as Authorization: Bearer");
  cmd.add_flag("--quiet", o.quiet, "no access log on stderr");
  cmd.callback([&action, args, max_points] {
    action = [args, max_points] {
      service::ServiceOptions options = args->options;
      options.max_points = static_cast<std::uint64_t>(*max_points);
      if (!args->token_file.empty()) options.token = read_token(args->token_file);
      // A request's buffers (a swing's 150 kB answer, a result file) are
      // above glibc's default mmap threshold: each would be mapped, faulted
      // in page by page and unmapped again, which costs more than writing
      // the answer. Freed memory stays with the process instead (up to
      // 64 MiB per arena before it is returned).
      mallopt(M_MMAP_THRESHOLD, 32 << 20);
      mallopt(M_TRIM_THRESHOLD, 64 << 20);
      // The signals go to one thread that stops the service; every other
      // thread (started below) inherits the mask.
      sigset_t signals;
      sigemptyset(&signals);
      sigaddset(&signals, SIGINT);
      sigaddset(&signals, SIGTERM);
      pthread_sigmask(SIG_BLOCK, &signals, nullptr);
      std::unique_ptr<service::Service> svc;
      try {
        svc = std::make_unique<service::Service>(options);
      } catch (const std::invalid_argument& e) {
        std::cerr << "limbmatch: " << e.what() << '\n';
        return 2;
      }
      std::cerr << "limbmatch: serving on http://" << options.host << ':' << svc->port()
                << " (data " << options.data_dir << ")" << std::endl;
      std::thread waiter([&svc, signals] {
        int sig = 0;
        sigwait(&signals, &sig);
        svc->stop();
      });
      const bool clean = svc->run();
      waiter.join();
      std::cerr << "limbmatch: stopped" << std::endl;
      if (!clean) {
        // A connection thread still holds the server: leave without
        // destroying it (every job record is already final or queued).
        std::fflush(nullptr);
        std::_Exit(0);
      }
      return 0;
    };
  });
}

}  // namespace limbmatch::cli
