// `limbmatch serve` end to end: the real program on a free loopback port and
// a temporary data directory, driven over HTTP. Shipped jobs give the
// results `limbmatch run` gives; eight jobs on two job threads all finish;
// a full queue says 429; running and queued jobs cancel; bad requests get
// the right status and a JSON error and leave the service answering; after
// kill -9 finished results are intact, the running job is interrupted and
// the queued ones run; SIGTERM exits 0 within a second; the Python client of
// docs/ works. Every wait is bounded.
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <netinet/in.h>
#include <arpa/inet.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "limbmatch/io/json_input.hpp"
#include "test_support.hpp"

// Last: its system headers define macros that Eigen's names would meet.
#include <httplib.h>

namespace limbmatch {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using test::read_file;
using test::run_cli;
using test::source_path;

std::string fresh_dir(const std::string& name) { return test::fresh_dir("serve", name); }

// A `limbmatch serve` process.
class Server {
 public:
  Server(std::string data, std::vector<std::string> extra = {})
      : data_(std::move(data)), extra_(std::move(extra)) {
    start();
  }
  ~Server() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  void start() {
    log_ = data_ + ".log." + std::to_string(starts_++);
    // A log an earlier process of the same pid left would show its port
    // until the child truncates it: gone before the child starts.
    fs::remove(log_);
    std::vector<std::string> args = {LIMBMATCH_CLI, "serve", "--data", data_, "--port", "0"};
    args.insert(args.end(), extra_.begin(), extra_.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      const int fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, STDERR_FILENO);
      ::dup2(fd, STDOUT_FILENO);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    const std::regex serving("serving on http://127\\.0\\.0\\.1:([0-9]+)");
    const auto deadline = Clock::now() + std::chrono::seconds(20);
    while (Clock::now() < deadline) {
      std::smatch m;
      const std::string log = read_file(log_);
      if (std::regex_search(log, m, serving)) {
        port_ = std::stoi(m[1]);
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    FAIL() << "the service did not start: " << read_file(log_);
  }

  // Sends `sig` and waits (at most `limit`) for the exit; returns the exit
  // code (-1: killed by a signal, -2: still running after `limit`).
  int stop(int sig, std::chrono::milliseconds limit, double* seconds = nullptr) {
    const auto t0 = Clock::now();
    ::kill(pid_, sig);
    int status = 0;
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (Clock::now() - t0 > limit) return -2;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (seconds) *seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  int port() const { return port_; }
  std::string log() const { return read_file(log_); }

  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_connection_timeout(5);
    c.set_read_timeout(30);
    return c;
  }

 private:
  std::string data_, log_;
  std::vector<std::string> extra_;
  pid_t pid_ = -1;
  int port_ = 0;
  int starts_ = 0;
};

Json body_of(const httplib::Result& r) {
  if (!r) return nullptr;
  return Json::parse(r->body, nullptr, false);
}

// Submits a job document; returns its id ("" and a failure when refused).
std::string submit(httplib::Client& c, const std::string& text, int expect = 202) {
  auto r = c.Post("/v1/jobs", text, "application/json");
  if (!r) {
    ADD_FAILURE() << "no answer to POST /v1/jobs: " << httplib::to_string(r.error());
    return "";
  }
  EXPECT_EQ(r->status, expect) << r->body;
  if (r->status != 202) return "";
  EXPECT_EQ(r->get_header_value("Location"), "/v1/jobs/" + body_of(r)["id"].get<std::string>());
  return body_of(r)["id"].get<std::string>();
}

Json job_status(httplib::Client& c, const std::string& id) {
  return body_of(c.Get("/v1/jobs/" + id));
}

// Polls until the job's status is not one of `waiting` (at most `limit`).
Json wait_for(httplib::Client& c, const std::string& id, std::set<std::string> waiting,
              std::chrono::seconds limit = std::chrono::seconds(60)) {
  const auto deadline = Clock::now() + limit;
  Json s;
  while (Clock::now() < deadline) {
    s = job_status(c, id);
    if (s.is_object() && !waiting.count(s.value("status", ""))) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "job " << id << " still " << s.dump() << " after " << limit.count() << " s";
  return s;
}

Json wait_done(httplib::Client& c, const std::string& id) {
  return wait_for(c, id, {"queued", "running"});
}

// results.json without what differs between two runs of one job: ids,
// thread counts, where the job came from, and every timing ("seconds").
void strip_timings(Json& j) {
  if (j.is_object()) {
    j.erase("seconds");
    for (auto& [k, v] : j.items()) strip_timings(v);
  } else if (j.is_array()) {
    for (auto& v : j) strip_timings(v);
  }
}

Json comparable(Json results) {
  for (const char* key : {"run_id", "threads_requested", "threads_used", "source"}) results.erase(key);
  strip_timings(results);
  return results;
}

// The first differences between two documents (paths), for a failure message.
void differences(const Json& a, const Json& b, const std::string& path, std::vector<std::string>& out) {
  if (out.size() >= 10) return;
  if (a.type() != b.type()) return out.push_back(path + ": " + a.dump().substr(0, 80) + " vs " + b.dump().substr(0, 80));
  if (a.is_object()) {
    for (const auto& [k, v] : a.items())
      if (!b.contains(k)) out.push_back(path + "." + k + ": only in the first");
      else differences(v, b[k], path + "." + k, out);
    for (const auto& [k, v] : b.items())
      if (!a.contains(k)) out.push_back(path + "." + k + ": only in the second");
  } else if (a.is_array()) {
    if (a.size() != b.size()) out.push_back(path + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " elements");
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) differences(a[i], b[i], path + "[" + std::to_string(i) + "]", out);
  } else if (a != b) {
    out.push_back(path + ": " + a.dump() + " vs " + b.dump());
  }
}

std::string differences(const Json& a, const Json& b) {
  std::vector<std::string> out;
  differences(a, b, "", out);
  std::string text;
  for (const auto& d : out) text += d + "\n";
  return text;
}


// A job whose search takes far longer than any test waits (it is always
// cancelled, interrupted or killed).
std::string long_job() {
  Json doc = load_json_file(source_path("problems/sys_h_kinematic_grid.json"));
  doc["search"]["position_step"] = 0.01;
  doc["search"]["max_points"] = 1e14;
  return doc.dump();
}

std::string small_job() { return read_file(source_path("problems/sys_h_full.json")); }

// Compares the service's results of job `id` with `limbmatch run`'s in `dir`:
// results.json aside from timings and ids, every other file byte for byte.
void expect_same_results(httplib::Client& c, const std::string& id, const std::string& dir) {
  auto r = c.Get("/v1/jobs/" + id + "/results");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const std::string diff = differences(comparable(Json::parse(r->body)),
                                       comparable(load_json_file(dir + "/results.json")));
  EXPECT_TRUE(diff.empty()) << "results.json differs from limbmatch run's:\n" << diff;
  const Json status = job_status(c, id);
  std::set<std::string> served;
  for (const auto& f : status["files"]) {
    const std::string name = f.get<std::string>();
    served.insert(name);
    if (name == "results.json") continue;
    auto file = c.Get("/v1/jobs/" + id + "/files/" + name);
    ASSERT_TRUE(file);
    EXPECT_EQ(file->status, 200) << name;
    if (name.ends_with(".csv")) {
      EXPECT_EQ(file->get_header_value("Content-Type"), "text/csv; charset=utf-8");
    }
    if (name == "report.html") {
      // The report names its run (and its job's source), so it is the
      // service's own: the page of this job's results.
      EXPECT_EQ(file->get_header_value("Content-Type"), "text/html; charset=utf-8");
      EXPECT_NE(file->body.find(Json::parse(r->body)["run_id"].get<std::string>()), std::string::npos);
      continue;
    }
    EXPECT_TRUE(file->body == read_file(dir + "/" + name)) << name << " differs";
  }
  std::set<std::string> written;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != "manifest.json") written.insert(e.path().filename().string());
  EXPECT_EQ(served, written);
}

TEST(Serve, ShippedJobsGiveTheResultsOfLimbmatchRun) {
  const std::string data = fresh_dir("shipped");
  Server server(data, {"--max-running", "2", "--quiet"});
  auto c = server.client();
  std::vector<std::pair<std::string, std::string>> jobs;  // file, id
  for (const auto& name : test::shipped_jobs(true)) {
    const std::string file = source_path("problems/" + name);
    jobs.emplace_back(file, submit(c, read_file(file)));
  }
  ASSERT_GE(jobs.size(), test::kSanitized ? 3u : 5u);
  for (const auto& [file, id] : jobs) {
    const std::string dir = fresh_dir("cli_" + fs::path(file).stem().string());
    const auto cli = run_cli("run " + file + " --out " + dir + " --threads 1 --quiet");
    ASSERT_EQ(cli.exit_code, 0) << cli.err;
    const Json s = wait_done(c, id);
    ASSERT_EQ(s["status"], "done") << file << ": " << s.dump();
    EXPECT_EQ(s["fraction"], 1.0);
    EXPECT_FALSE(s["started_at"].is_null());
    EXPECT_FALSE(s["finished_at"].is_null());
    expect_same_results(c, id, dir);
    // On disk too, one whole set.
    EXPECT_TRUE(fs::exists(data + "/jobs/" + id + "/manifest.json"));
  }
  // Listing: newest first, paginated, filtered.
  auto page1 = body_of(c.Get("/v1/jobs?limit=2"));
  ASSERT_EQ(page1["jobs"].size(), 2u);
  EXPECT_EQ(page1["jobs"][0]["id"], jobs.back().second);
  EXPECT_EQ(page1["jobs"][1]["id"], jobs[jobs.size() - 2].second);
  ASSERT_TRUE(page1["next"].is_string());
  auto page2 = body_of(c.Get(page1["next"].get<std::string>()));
  ASSERT_GE(page2["jobs"].size(), 1u);
  EXPECT_EQ(page2["jobs"][0]["id"], jobs[jobs.size() - 3].second);
  auto done = body_of(c.Get("/v1/jobs?status=done&limit=100"));
  EXPECT_EQ(done["jobs"].size(), jobs.size());
  EXPECT_TRUE(body_of(c.Get("/v1/jobs?status=queued"))["jobs"].empty());
}

TEST(Serve, SynchronousCallsAnswerAsTheCommandsDo) {
  Server server(fresh_dir("sync"), {"--quiet"});
  auto c = server.client();
  const std::string limb = source_path("problems/sys_h.json");
  auto coeffs = c.Post("/v1/coeffs", read_file(limb), "application/json");
  ASSERT_TRUE(coeffs);
  EXPECT_EQ(coeffs->status, 200);
  EXPECT_EQ(Json::parse(coeffs->body), Json::parse(run_cli("coeffs " + limb).out));
  auto modes = c.Post("/v1/modes?gravity=9.5", read_file(limb), "application/json");
  ASSERT_TRUE(modes);
  EXPECT_EQ(Json::parse(modes->body), Json::parse(run_cli("modes " + limb + " --gravity 9.5").out));
  const std::string swing = source_path("problems/sys_h_swing.json");
  auto sim = c.Post("/v1/simulate", read_file(swing), "application/json");
  ASSERT_TRUE(sim);
  EXPECT_EQ(sim->status, 200);
  EXPECT_TRUE(sim->body == run_cli("simulate " + swing).out) << "simulate differs";
  const std::string job = source_path("problems/sys_h_kinematic.json");
  auto valid = c.Post("/v1/validate", read_file(job), "application/json");
  ASSERT_TRUE(valid);
  EXPECT_EQ(valid->status, 200);
  EXPECT_EQ(Json::parse(valid->body), Json::parse(run_cli("validate " + job).out));
  // An invalid job: the problems `limbmatch validate` prints, as a list.
  Json bad = load_json_file(job);
  bad["reference"]["thigh"]["masses"][1]["position"] = 0.7;
  bad["search"]["position_step"] = -1;
  const std::string bad_file = test::write_temp("serve_bad_job.json", bad.dump());
  const auto cli = run_cli("validate " + bad_file);
  ASSERT_EQ(cli.exit_code, 2);
  auto refused = c.Post("/v1/validate", bad.dump(), "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 400);
  const Json problems = body_of(refused)["error"]["problems"];
  ASSERT_GE(problems.size(), 2u);
  std::string lines;
  for (const auto& p : problems)
    lines += bad_file + ": " + p["path"].get<std::string>() + ": " + p["reason"].get<std::string>() + "\n";
  EXPECT_EQ(lines, cli.err);
  auto version = body_of(c.Get("/v1/version"));
  EXPECT_TRUE(version["limbmatch_version"].is_string());
}

TEST(Serve, EightJobsOnTwoJobThreadsAllFinish) {
  Server server(fresh_dir("eight"), {"--max-running", "2", "--quiet"});
  // Under AddressSanitizer the smallest shipped job (24 designs to verify).
  const std::string file =
      source_path(test::kSanitized ? "problems/sys_h_full.json" : "problems/sys_h_kinematic.json");
  const std::string dir = fresh_dir("eight_cli");
  ASSERT_EQ(run_cli("run " + file + " --out " + dir + " --threads 1 --quiet").exit_code, 0);
  std::vector<std::future<std::string>> submitted;
  for (int i = 0; i < 8; ++i)
    submitted.push_back(std::async(std::launch::async, [&] {
      auto c = server.client();
      return submit(c, read_file(file));
    }));
  std::set<std::string> ids;
  for (auto& f : submitted) ids.insert(f.get());
  ASSERT_EQ(ids.size(), 8u);  // distinct, random
  auto c = server.client();
  int most_running = 0;
  for (const auto& id : ids) {
    most_running = std::max(most_running, body_of(c.Get("/v1/health"))["running"].get<int>());
    const Json s = wait_done(c, id);
    ASSERT_EQ(s["status"], "done") << s.dump();
    expect_same_results(c, id, dir);
  }
  EXPECT_LE(most_running, 2);
  EXPECT_EQ(body_of(c.Get("/v1/jobs?status=done"))["jobs"].size(), 8u);
}

TEST(Serve, FullQueueAndCancellation) {
  Server server(fresh_dir("queue"),
                {"--max-running", "1", "--max-queue", "2", "--max-points", "1e15", "--quiet"});
  auto c = server.client();
  const std::string running = submit(c, long_job());
  ASSERT_EQ(wait_for(c, running, {"queued"})["status"], "running");
  const std::string queued1 = submit(c, small_job());
  const std::string queued2 = submit(c, small_job());
  auto full = c.Post("/v1/jobs", small_job(), "application/json");
  ASSERT_TRUE(full);
  EXPECT_EQ(full->status, 429);
  EXPECT_FALSE(full->get_header_value("Retry-After").empty());
  EXPECT_EQ(body_of(full)["error"]["code"], "queue_full");
  // A queued job cancels at once; the running one within 0.1 s of work.
  auto cq = c.Delete("/v1/jobs/" + queued1);
  ASSERT_TRUE(cq);
  EXPECT_EQ(cq->status, 200);
  EXPECT_EQ(body_of(cq)["status"], "cancelled");
  const auto t0 = Clock::now();
  auto cr = c.Delete("/v1/jobs/" + running);
  ASSERT_TRUE(cr);
  EXPECT_EQ(cr->status, 200);
  EXPECT_EQ(body_of(cr)["status"], "cancelled") << cr->body;
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);
  // The other queued job runs; a done job cannot be cancelled.
  EXPECT_EQ(wait_done(c, queued2)["status"], "done");
  auto again = c.Delete("/v1/jobs/" + queued2);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 409);
  auto results = c.Get("/v1/jobs/" + running + "/results");
  ASSERT_TRUE(results);
  EXPECT_EQ(results->status, 409);
  EXPECT_EQ(body_of(c.Get("/v1/jobs?status=cancelled"))["jobs"].size(), 2u);
}

// Polls until the running job is in `phase` (its work under way).
Json wait_for_phase(httplib::Client& c, const std::string& id, const std::string& phase) {
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  Json s;
  while (Clock::now() < deadline) {
    s = job_status(c, id);
    if (s.value("status", "") != "queued" && s.value("status", "") != "running") break;
    if (s["phase"] == phase) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ADD_FAILURE() << "job " << id << " never in phase " << phase << ": " << s.dump();
  return s;
}

// Cancellation is per job (its own token, polled within 0.1 s of work): of
// two jobs searching side by side, DELETE stops the one it names, promptly,
// and the other searches on. DELETE answers once the job has ended (it
// waits up to 2 s), so its round trip is the time from the request to the
// work stopping; a token nobody polled would leave the job running past
// that wait. The bound is generous for a loaded machine (and
// AddressSanitizer); the latency is printed.
TEST(Serve, CancellingARunningJobStopsItsWorkAndNoOther) {
  Server server(fresh_dir("cancel"), {"--max-running", "2", "--max-points", "1e15", "--quiet"});
  auto c = server.client();
  const std::string first = submit(c, long_job());
  const std::string second = submit(c, long_job());
  wait_for_phase(c, first, "search");
  wait_for_phase(c, second, "search");
  const auto t0 = Clock::now();
  auto deleted = c.Delete("/v1/jobs/" + first);
  const double latency = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_TRUE(deleted);
  EXPECT_EQ(deleted->status, 200);
  const Json cancelled = body_of(deleted);
  ASSERT_EQ(cancelled["status"], "cancelled") << deleted->body;
  EXPECT_EQ(cancelled["error"]["code"], "cancelled");
  EXPECT_FALSE(cancelled["finished_at"].is_null());
  EXPECT_LT(latency, 2.0);
  std::printf("[ cancel   ] DELETE to the job's end: %.1f ms\n", 1000.0 * latency);
  RecordProperty("cancel_latency_ms", static_cast<int>(1000.0 * latency));
  // The phases it went through are recorded; the search was cut short.
  ASSERT_TRUE(cancelled["phases"].is_array());
  EXPECT_EQ(job_status(c, first)["status"], "cancelled");  // and stays so

  // The other job's token was not touched: it still searches.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const Json other = job_status(c, second);
  EXPECT_EQ(other["status"], "running") << other.dump();
  EXPECT_EQ(other["phase"], "search");
  auto health = body_of(c.Get("/v1/health"));
  EXPECT_EQ(health["running"], 1);

  const auto t1 = Clock::now();
  auto second_deleted = c.Delete("/v1/jobs/" + second);
  const double second_latency = std::chrono::duration<double>(Clock::now() - t1).count();
  ASSERT_TRUE(second_deleted);
  EXPECT_EQ(body_of(second_deleted)["status"], "cancelled") << second_deleted->body;
  EXPECT_LT(second_latency, 2.0);
  std::printf("[ cancel   ] the second job: %.1f ms\n", 1000.0 * second_latency);
  EXPECT_EQ(body_of(c.Get("/v1/health"))["running"], 0);
}

// A raw request: what httplib::Client would not send.
std::string raw_request(int port, const std::string& text, bool half_close) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  timeval tv{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::string answer;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
    (void)!::write(fd, text.data(), text.size());
    if (half_close) ::shutdown(fd, SHUT_WR);
    char buf[4096];
    ssize_t n = 0;
    while ((n = ::read(fd, buf, sizeof buf)) > 0) answer.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return answer;
}

TEST(Serve, BadRequestsGetTheirStatusAndAJsonError) {
  Server server(fresh_dir("bad"), {"--max-body-bytes", "100000", "--max-points", "1000", "--quiet"});
  auto c = server.client();
  const std::string done = submit(c, small_job());
  ASSERT_EQ(wait_done(c, done)["status"], "done");
  const std::string job = small_job();
  struct Case {
    std::string name;
    std::function<httplib::Result()> send;
    int status;
    std::string code;
  };
  const std::string unknown = "/v1/jobs/00000000-0000-4000-8000-000000000000";
  std::vector<Case> cases = {
      {"malformed JSON", [&] { return c.Post("/v1/jobs", "{\"limbmatch\": ", "application/json"); }, 400, "malformed_json"},
      {"truncated body", [&] { return c.Post("/v1/jobs", job.substr(0, job.size() / 2), "application/json"); }, 400, "malformed_json"},
      {"not an object", [&] { return c.Post("/v1/jobs", "[1, 2]", "application/json"); }, 400, "invalid_job"},
      {"invalid job", [&] { return c.Post("/v1/jobs", "{\"limbmatch\": 1}", "application/json"); }, 400, "invalid_job"},
      {"duplicate key", [&] { return c.Post("/v1/coeffs", "{\"thigh\": {}, \"thigh\": {}}", "application/json"); }, 400, "malformed_json"},
      {"too deep", [&] { return c.Post("/v1/coeffs", std::string(100, '[') + std::string(100, ']'), "application/json"); }, 400, "malformed_json"},
      {"invalid limb", [&] { return c.Post("/v1/coeffs", "{\"thigh\": 1}", "application/json"); }, 400, "invalid_input"},
      {"wrong content type", [&] { return c.Post("/v1/jobs", job, "text/plain"); }, 415, "unsupported_media_type"},
      {"oversized body", [&] { return c.Post("/v1/jobs", std::string(200000, ' '), "application/json"); }, 413, "payload_too_large"},
      {"grid above --max-points", [&] { return c.Post("/v1/jobs", read_file(source_path("problems/sys_h_kinematic_grid.json")), "application/json"); }, 422, "grid_too_large"},
      {"unknown id", [&] { return c.Get(unknown); }, 404, "not_found"},
      {"malformed id", [&] { return c.Get("/v1/jobs/12"); }, 404, "not_found"},
      {"huge id", [&] { return c.Get("/v1/jobs/" + std::string(5000, 'a')); }, 404, "not_found"},
      {"unknown path", [&] { return c.Get("/v2/health"); }, 404, "not_found"},
      {"dotdot file", [&] { return c.Get("/v1/jobs/" + done + "/files/..%2F..%2Fjobs.sqlite"); }, 404, "not_found"},
      {"dotdot segment", [&] { return c.Get("/v1/jobs/" + done + "/files/../../jobs.sqlite"); }, 404, "not_found"},
      {"unlisted file", [&] { return c.Get("/v1/jobs/" + done + "/files/jobs.sqlite"); }, 404, "not_found"},
      {"cancel unknown", [&] { return c.Delete(unknown); }, 404, "not_found"},
      {"wrong method", [&] { return c.Put("/v1/health", "", "application/json"); }, 405, "method_not_allowed"},
      {"wrong method on jobs", [&] { return c.Delete("/v1/jobs"); }, 405, "method_not_allowed"},
      {"GET a POST call", [&] { return c.Get("/v1/simulate"); }, 405, "method_not_allowed"},
      {"bad status filter", [&] { return c.Get("/v1/jobs?status=finished"); }, 400, "bad_parameter"},
      {"bad limit", [&] { return c.Get("/v1/jobs?limit=-3"); }, 400, "bad_parameter"},
      {"bad gravity", [&] { return c.Post("/v1/modes?gravity=-1", read_file(source_path("problems/sys_h.json")), "application/json"); }, 400, "invalid_input"},
      {"cancel a done job", [&] { return c.Delete("/v1/jobs/" + done); }, 409, "conflict"},
      {"number beyond a double", [&] { return c.Post("/v1/coeffs", "{\"thigh\": 1e999}", "application/json"); }, 400, "malformed_json"},
  };
  for (const auto& k : cases) {
    SCOPED_TRACE(k.name);
    auto r = k.send();
    ASSERT_TRUE(r) << "no answer";
    EXPECT_EQ(r->status, k.status) << r->body;
    const Json body = body_of(r);
    ASSERT_TRUE(body.is_object()) << r->body;
    EXPECT_EQ(body["error"]["code"], k.code) << r->body;
    EXPECT_TRUE(body["error"]["message"].is_string());
    EXPECT_TRUE(body["error"]["problems"].is_array());
    auto health = c.Get("/v1/health");
    ASSERT_TRUE(health);
    EXPECT_EQ(health->status, 200);
  }
  // What no well-behaved client sends: a body shorter than its length
  // (the connection closed), a garbage request line, an unknown method.
  raw_request(server.port(),
              "POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
              "Content-Length: 1000\r\n\r\n{\"limbmatch\"",
              true);
  raw_request(server.port(), "GARBAGE\r\n\r\n", true);
  raw_request(server.port(), "BREW /v1/health HTTP/1.1\r\nHost: x\r\n\r\n", true);
  raw_request(server.port(), std::string(100000, 'x'), true);
  auto health = c.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_EQ(body_of(c.Get("/v1/jobs?limit=100"))["jobs"].size(), 1u);  // nothing else stored
}

TEST(Serve, TokenRequiredWhenGiven) {
  const std::string token_file = test::write_temp("serve_token", "s3cret-token\n");
  Server server(fresh_dir("token"), {"--token-file", token_file});
  auto c = server.client();
  auto none = c.Get("/v1/health");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 401);
  EXPECT_EQ(body_of(none)["error"]["code"], "unauthorized");
  c.set_bearer_token_auth("wrong");
  EXPECT_EQ(c.Get("/v1/health")->status, 401);
  c.set_bearer_token_auth("s3cret-token-and-more");
  EXPECT_EQ(c.Post("/v1/jobs", small_job(), "application/json")->status, 401);
  c.set_bearer_token_auth("s3cret-token");
  EXPECT_EQ(c.Get("/v1/health")->status, 200);
  // Binding beyond loopback without a token is refused.
  const auto refused = run_cli("serve --data " + fresh_dir("token_any") + " --host 0.0.0.0 --port 0");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("token"), std::string::npos);
  // The access log: one line per request.
  EXPECT_NE(server.log().find("GET /v1/health 401 "), std::string::npos);
  EXPECT_NE(server.log().find("GET /v1/health 200 "), std::string::npos);
}

TEST(Serve, KillNineThenRestartKeepsResultsAndRunsTheQueue) {
  const std::string data = fresh_dir("kill");
  Server server(data, {"--max-running", "1", "--max-points", "1e15", "--quiet"});
  auto c = server.client();
  const std::string finished = submit(c, small_job());
  ASSERT_EQ(wait_done(c, finished)["status"], "done");
  const std::string results = c.Get("/v1/jobs/" + finished + "/results")->body;
  const std::string csv = c.Get("/v1/jobs/" + finished + "/files/designs.csv")->body;
  const std::string running = submit(c, long_job());
  ASSERT_EQ(wait_for(c, running, {"queued"})["status"], "running");
  const std::string queued1 = submit(c, small_job());
  const std::string queued2 = submit(c, small_job());
  ASSERT_EQ(server.stop(SIGKILL, std::chrono::seconds(5)), -1);

  server.start();
  auto c2 = server.client();
  EXPECT_EQ(job_status(c2, running)["status"], "interrupted");
  EXPECT_EQ(job_status(c2, running)["error"]["code"], "interrupted");
  EXPECT_TRUE(c2.Get("/v1/jobs/" + finished + "/results")->body == results);
  EXPECT_TRUE(c2.Get("/v1/jobs/" + finished + "/files/designs.csv")->body == csv);
  EXPECT_EQ(wait_done(c2, queued1)["status"], "done");
  EXPECT_EQ(wait_done(c2, queued2)["status"], "done");

  // SIGTERM: running jobs interrupted, exit 0 within a second.
  const std::string again = submit(c2, long_job());
  ASSERT_EQ(wait_for(c2, again, {"queued"})["status"], "running");
  const std::string waiting = submit(c2, small_job());
  double seconds = 0.0;
  EXPECT_EQ(server.stop(SIGTERM, std::chrono::seconds(5), &seconds), 0);
  EXPECT_LT(seconds, 1.0);
  server.start();
  auto c3 = server.client();
  EXPECT_EQ(job_status(c3, again)["status"], "interrupted");
  EXPECT_EQ(wait_done(c3, waiting)["status"], "done");
  EXPECT_TRUE(c3.Get("/v1/jobs/" + finished + "/results")->body == results);
}

// `limbmatch serve` is limbmatch-serve from limbmatch's own directory: its
// options and help, and a clear refusal where limbmatch stands alone.
TEST(Serve, LimbmatchServeRunsTheServiceProgramBesideIt) {
  const auto help = run_cli("serve --help");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("--max-running"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("limbmatch serve"), std::string::npos) << help.out;
  const auto bad = run_cli("serve --port 70000 --data " + fresh_dir("bad_port"));
  EXPECT_EQ(bad.exit_code, 2) << bad.err;

  const std::string alone = fresh_dir("alone");
  fs::create_directories(alone);
  const std::string copy = alone + "/limbmatch";
  fs::copy_file(LIMBMATCH_CLI, copy);
  fs::permissions(copy, fs::perms::owner_all);
  const std::string err = alone + "/err";
  const int status =
      std::system((copy + " serve --data " + alone + "/data 2>" + err + " </dev/null").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(read_file(err).find(alone + "/limbmatch-serve"), std::string::npos) << read_file(err);
  EXPECT_FALSE(fs::exists(alone + "/data"));
}

TEST(Serve, PythonClientPrintsTheLightestDesign) {
  Server server(fresh_dir("python"), {"--quiet"});
  const std::string out = ::testing::TempDir() + "serve_client_" + std::to_string(::getpid());
  const std::string cmd = "/usr/bin/python3 " + source_path("docs/client.py") + " " +
                          source_path("problems/sys_h_kinematic.json") + " --url http://127.0.0.1:" +
                          std::to_string(server.port()) + " --timeout 60 >" + out + " 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string printed = read_file(out);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << printed;
  const Json answer = Json::parse(printed);
  EXPECT_TRUE(answer["total_mass"].is_number());
  EXPECT_TRUE(answer["variables"].is_object());
}

}  // namespace
}  // namespace limbmatch
