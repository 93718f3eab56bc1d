// A load client for `limbmatch serve` (benchmarks/harness/serve_bench.py):
// N threads, each on one keep-alive connection, send the same request for a
// number of seconds; prints {"requests", "seconds", "per_s", "bytes"} as JSON.
// A C++ client, so that the figure is the service's and not a Python client's.
//
//   serve_load PORT CLIENTS SECONDS METHOD PATH [BODY_FILE]
#include <malloc.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: serve_load PORT CLIENTS SECONDS METHOD PATH [BODY_FILE]\n");
    return 2;
  }
  const int port = std::atoi(argv[1]);
  const int clients = std::atoi(argv[2]);
  const double seconds = std::atof(argv[3]);
  const std::string method = argv[4], path = argv[5];
  std::string body;
  if (argc > 6) {
    std::ifstream in(argv[6], std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    body = s.str();
  }
  // As limbmatch serve does: a 150 kB answer is not mapped and unmapped
  // afresh for every request.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  using Clock = std::chrono::steady_clock;
  std::atomic<long> requests{0}, bytes{0};
  std::atomic<int> failed{0};
  const auto t0 = Clock::now();
  const auto stop = t0 + std::chrono::duration<double>(seconds);
  std::vector<std::thread> threads;
  for (int i = 0; i < clients; ++i)
    threads.emplace_back([&] {
      httplib::Client c("127.0.0.1", port);
      c.set_keep_alive(true);
      c.set_tcp_nodelay(true);  // else Nagle holds the body for the delayed ACK of the headers
      c.set_read_timeout(30);
      while (Clock::now() < stop) {
        auto r = method == "POST" ? c.Post(path, body, "application/json") : c.Get(path);
        if (!r || r->status != 200) {
          failed = r ? r->status : -1;
          return;
        }
        ++requests;
        bytes += static_cast<long>(r->body.size());
      }
    });
  for (auto& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  if (failed != 0) {
    std::fprintf(stderr, "serve_load: a request failed (status %d)\n", failed.load());
    return 1;
  }
  std::printf("{\"requests\": %ld, \"seconds\": %.6f, \"per_s\": %.3f, \"bytes\": %ld}\n",
              requests.load(), elapsed, static_cast<double>(requests.load()) / elapsed,
              requests.load() > 0 ? bytes.load() / requests.load() : 0L);
  return 0;
}
