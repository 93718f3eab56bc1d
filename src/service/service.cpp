#include "limbmatch/service/service.hpp"

#include <arpa/inet.h>

#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "limbmatch/app/results.hpp"
#include "limbmatch/app/run.hpp"
#include "limbmatch/app/validation.hpp"
#include "limbmatch/core/threads.hpp"
#include "limbmatch/core/version.hpp"
#include "limbmatch/io/coefficients_json.hpp"
#include "limbmatch/io/job.hpp"
#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/io/output_files.hpp"
#include "limbmatch/io/simulation_json.hpp"
#include "limbmatch/service/job_store.hpp"
#include "limbmatch/sim/simulate.hpp"

// Last: its system headers define macros (resolv.h's _res) that Eigen's
// parameter names would meet.
#include <httplib.h>

namespace limbmatch::service {

namespace fs = std::filesystem;

bool is_loopback(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr a{};
  if (::inet_pton(AF_INET, host.c_str(), &a) == 1) return (ntohl(a.s_addr) >> 24) == 127;
  return false;
}

bool constant_time_equal(const std::string& a, const std::string& b) {
  // Every byte of the longer string is looked at, whatever matches.
  const std::size_t n = std::max(a.size(), b.size());
  volatile unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff = static_cast<unsigned char>(diff | (x ^ y));
  }
  return diff == 0;
}

namespace {

using Clock = std::chrono::steady_clock;

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// "2025-01-31T12:34:56.789Z"; null for 0 (not yet).
Json iso_time(double t) {
  if (t <= 0.0) return nullptr;
  const auto secs = static_cast<std::time_t>(t);
  std::tm tm{};
  ::gmtime_r(&secs, &tm);
  char buf[96];
  const int ms = static_cast<int>((t - static_cast<double>(secs)) * 1000.0);
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return std::string(buf);
}

Json problems_json(const std::vector<InputProblem>& problems) {
  Json list = Json::array();
  const std::size_t n = std::min(problems.size(), kMaxReportedProblems);
  for (std::size_t i = 0; i < n; ++i)
    list.push_back({{"path", problems[i].path}, {"reason", problems[i].reason}});
  return list;
}

Json error_object(const std::string& code, const std::string& message,
                  const Json& problems = Json::array()) {
  return {{"code", code}, {"message", message}, {"problems", problems}};
}

// The body moved in: httplib's set_content copies it.
void set_body(httplib::Response& res, int status, std::string body, const char* content_type) {
  res.status = status;
  res.body = std::move(body);
  res.headers.erase("Content-Type");
  res.set_header("Content-Type", content_type);
}

void send_json(httplib::Response& res, int status, const Json& body) {
  set_body(res, status, body.dump(2) + "\n", "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& code,
                const std::string& message, const Json& problems = Json::array(),
                const Json& extra = Json::object()) {
  Json error = error_object(code, message, problems);
  for (const auto& [k, v] : extra.items()) error[k] = v;
  send_json(res, status, {{"error", error}});
}

// An InputError as a 400 (or `status`): its problems, and its report as message.
void send_input_error(httplib::Response& res, const InputError& e, const std::string& code,
                      int status = 400) {
  std::string message = e.what();
  while (!message.empty() && message.back() == '\n') message.pop_back();
  send_error(res, status, code, message, problems_json(e.problems()));
}

bool valid_id(const std::string& id) {
  if (id.size() != 36) return false;
  for (std::size_t i = 0; i < id.size(); ++i) {
    const char c = id[i];
    if (i == 8 || i == 13 || i == 18 || i == 23) {
      if (c != '-') return false;
    } else if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) {
      return false;
    }
  }
  return true;
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t i = 0;
  while (i <= path.size()) {
    const std::size_t j = path.find('/', i);
    const std::size_t end = j == std::string::npos ? path.size() : j;
    if (end > i) parts.push_back(path.substr(i, end - i));
    if (j == std::string::npos) break;
    i = j + 1;
  }
  return parts;
}

std::string content_type_of(const std::string& name) {
  const std::string ext = fs::path(name).extension().string();
  if (ext == ".json") return "application/json";
  if (ext == ".csv") return "text/csv; charset=utf-8";
  if (ext == ".md") return "text/markdown; charset=utf-8";
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".txt") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

bool read_whole_file(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  out = std::move(s).str();
  return static_cast<bool>(in) || in.eof();
}

// The request's body must be JSON.
bool json_content_type(const httplib::Request& req) {
  std::string type = req.get_header_value("Content-Type");
  type = type.substr(0, type.find(';'));
  while (!type.empty() && type.back() == ' ') type.pop_back();
  for (auto& c : type) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return type == "application/json" ||
         (type.size() > 5 && type.compare(type.size() - 5, 5, "+json") == 0);
}

bool truthy(const std::string& s) { return s == "true" || s == "1" || s == "yes"; }

thread_local Clock::time_point t_request_start{};

}  // namespace

// A job being run: its token and where it stands.
struct RunningJob {
  Cancellation token;
  std::atomic<bool> shutdown{false};  // cancelled because the service stops: interrupted
  std::mutex mutex;
  std::string phase = "validate";
  double fraction = 0.0;
};

struct Service::Impl {
  ServiceOptions options;
  std::ostream& log;
  JobStore store;
  httplib::Server http;
  int bound_port = 0;
  int share = 1;  // threads per running job

  std::mutex mutex;                 // the queue, the running jobs, stopping
  std::condition_variable wake;     // a job was queued, or stop
  std::condition_variable ended;    // a running job ended
  std::deque<std::string> queue;
  std::map<std::string, std::shared_ptr<RunningJob>> running;
  bool stopping = false;
  std::vector<std::thread> workers;
  Cancellation sync_cancel;         // synchronous simulations, on stop
  std::mutex log_mutex;

  explicit Impl(ServiceOptions o)
      : options(std::move(o)), log(options.log ? *options.log : std::cerr),
        store(options.data_dir) {
    share = std::max(1, available_threads() / std::max(1, options.max_running));
    for (const JobRecord& r : store.queued()) queue.push_back(r.id);
    if (store.interrupted_on_open() > 0)
      note(std::to_string(store.interrupted_on_open()) +
           " job(s) were running when the service stopped: marked interrupted");
    if (!queue.empty()) note(std::to_string(queue.size()) + " queued job(s) to run");
    setup_http();
    bound_port = options.port == 0 ? http.bind_to_any_port(options.host)
                                   : (http.bind_to_port(options.host, options.port) ? options.port : -1);
    if (bound_port < 0)
      throw std::runtime_error("cannot listen on " + options.host + ":" +
                               std::to_string(options.port));
  }

  void note(const std::string& text) {
    const std::lock_guard lock(log_mutex);
    log << "limbmatch: " << text << '\n' << std::flush;
  }

  std::string job_dir(const std::string& id) const {
    return (fs::path(options.data_dir) / "jobs" / id).string();
  }

  // ---- jobs --------------------------------------------------------------

  void worker_loop() {
    for (;;) {
      std::string id;
      std::shared_ptr<RunningJob> job;
      {
        std::unique_lock lock(mutex);
        wake.wait(lock, [&] { return stopping || !queue.empty(); });
        if (stopping) return;
        id = queue.front();
        queue.pop_front();
        job = std::make_shared<RunningJob>();
        running[id] = job;
      }
      // Outside the lock: status polls wait for no commit. A DELETE that
      // comes first finds the job in `running`; its token stops it at once.
      store.set_running(id, unix_now());
      execute(id, *job);
      {
        const std::lock_guard lock(mutex);
        running.erase(id);
      }
      ended.notify_all();
    }
  }

  void execute(const std::string& id, RunningJob& state) {
    const auto record = store.get(id);
    JobStatus status = JobStatus::failed;
    Json error = nullptr, summary = nullptr;
    try {
      if (!record) throw std::runtime_error("the job's record is gone");
      const Job job = parse_job(parse_json_text(record->job, "job"), "job");
      RunOptions ro;
      ro.threads = share;
      if (job.search.options.threads > 0 && job.search.options.threads < share)
        ro.threads = job.search.options.threads;
      ro.force = record->force;
      ro.force_hint = "?force=true";
      ro.output_dir = job_dir(id);
      ro.cancel = &state.token;
      ro.progress = [&state](const std::string& phase, double fraction) {
        const std::lock_guard lock(state.mutex);
        state.phase = phase;
        state.fraction = fraction;
      };
      RunReport report;
      tbb::task_arena arena(*ro.threads);
      arena.execute([&] { report = run_job(job, ro); });
      if (report.cancelled) {
        status = state.shutdown ? JobStatus::interrupted : JobStatus::cancelled;
        error = error_object(to_string(status), state.shutdown
                                                    ? "the service stopped while the job ran"
                                                    : "cancelled by a request");
      } else {
        status = JobStatus::done;
      }
      Json phases = Json::array();
      for (const auto& p : report.phases) phases.push_back({{"phase", p.phase}, {"seconds", p.seconds}});
      Json files = Json::array();
      for (const auto& f : report.files) files.push_back(fs::path(f).filename().string());
      summary = {{"run_id", report.run_id},
                 {"threads", report.threads.used},
                 {"phases", phases},
                 {"finished", report.finished},
                 {"files", files},
                 {"points", report.summary.points},
                 {"solutions", report.summary.solutions}};
    } catch (const InputError& e) {
      std::string message = e.what();
      while (!message.empty() && message.back() == '\n') message.pop_back();
      error = error_object("invalid_job", message, problems_json(e.problems()));
    } catch (const std::exception& e) {
      error = error_object("failed", e.what());
    }
    store.set_final(id, status, unix_now(), error.is_null() ? "" : error.dump(),
                    summary.is_null() ? "" : summary.dump());
  }

  Json status_json(const JobRecord& r, bool brief = false) {
    Json j;
    j["id"] = r.id;
    j["status"] = to_string(r.status);
    Json phase = nullptr;
    double fraction = r.status == JobStatus::done ? 1.0 : 0.0;
    if (r.status == JobStatus::running) {
      std::shared_ptr<RunningJob> job;
      {
        const std::lock_guard lock(mutex);
        if (auto it = running.find(r.id); it != running.end()) job = it->second;
      }
      if (job) {
        const std::lock_guard lock(job->mutex);
        phase = job->phase;
        fraction = job->fraction;
      }
    }
    j["phase"] = phase;
    j["fraction"] = fraction;
    j["created_at"] = iso_time(r.created);
    j["started_at"] = iso_time(r.started);
    j["finished_at"] = iso_time(r.finished);
    const double now = unix_now();
    j["seconds"] = {
        {"queued", r.started > 0 ? r.started - r.created
                                 : (r.finished > 0 ? r.finished - r.created : now - r.created)},
        {"running", r.started > 0 ? (r.finished > 0 ? r.finished - r.started : now - r.started) : 0.0}};
    j["error"] = r.error.empty() ? Json(nullptr) : Json::parse(r.error);
    const std::string self = "/v1/jobs/" + r.id;
    Json links = {{"self", self}};
    if (r.status == JobStatus::done) links["results"] = self + "/results";
    if (!r.summary.empty()) {
      const Json s = Json::parse(r.summary);
      if (!brief) {
        j["phases"] = s.value("phases", Json::array());
        j["threads"] = s.value("threads", 0);
        j["run_id"] = s.value("run_id", "");
        j["points"] = s.value("points", 0);
        j["solutions"] = s.value("solutions", 0);
      }
      if (r.status == JobStatus::done) {
        Json files = Json::array();
        for (const auto& f : s.value("files", Json::array())) {
          const std::string name = f.get<std::string>();
          if (name == kManifestName) continue;
          files.push_back(name);
          if (!brief) links["files"][name] = self + "/files/" + name;
        }
        j["files"] = files;
      }
    }
    j["links"] = links;
    return j;
  }

  // ---- HTTP ----------------------------------------------------------------

  void setup_http() {
    const std::size_t pool = std::max<std::size_t>(8, 4 * static_cast<std::size_t>(available_threads()));
    http.new_task_queue = [pool] { return new httplib::ThreadPool(pool); };
    http.set_payload_max_length(options.max_body_bytes);
    http.set_keep_alive_timeout(2);
    http.set_keep_alive_max_count(1000);  // a polling client keeps its connection
    http.set_read_timeout(5);
    http.set_write_timeout(5);
    http.set_tcp_nodelay(true);

    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      t_request_start = Clock::now();
      if (options.token.empty()) return httplib::Server::HandlerResponse::Unhandled;
      const std::string auth = req.get_header_value("Authorization");
      const std::string prefix = "Bearer ";
      const bool ok = auth.size() > prefix.size() && auth.compare(0, prefix.size(), prefix) == 0 &&
                      constant_time_equal(auth.substr(prefix.size()), options.token);
      if (ok) return httplib::Server::HandlerResponse::Unhandled;
      res.set_header("WWW-Authenticate", "Bearer");
      send_error(res, 401, "unauthorized", "a valid Authorization: Bearer token is required");
      return httplib::Server::HandlerResponse::Handled;
    });
    // httplib's own refusals (413, 400 for a request it cannot read, 414 ...)
    // get the same JSON error body as the service's.
    http.set_error_handler(httplib::Server::HandlerWithResponse(
        [](const httplib::Request&, httplib::Response& res) {
      if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
      std::string code = "bad_request", message = "the request cannot be read";
      if (res.status == 413) code = "payload_too_large", message = "the body is larger than the service takes";
      if (res.status == 414) code = "uri_too_long", message = "the request's URI is too long";
      if (res.status == 404) code = "not_found", message = "no such resource";
      if (res.status >= 500) code = "internal", message = "internal error";
      send_error(res, res.status, code, message);
      return httplib::Server::HandlerResponse::Handled;
    }));
    http.set_exception_handler([this](const httplib::Request&, httplib::Response& res,
                                      std::exception_ptr ep) {
      std::string what = "unknown error";
      try {
        if (ep) std::rethrow_exception(ep);
      } catch (const std::exception& e) {
        what = e.what();
      } catch (...) {
      }
      note("internal error: " + what);
      send_error(res, 500, "internal", what);
    });
    http.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
      if (options.quiet) return;
      const double ms = t_request_start == Clock::time_point{}
                            ? 0.0
                            : std::chrono::duration<double, std::milli>(Clock::now() - t_request_start).count();
      t_request_start = {};
      char buf[64];
      std::snprintf(buf, sizeof buf, " %d %.3f ms", res.status, ms);
      const std::lock_guard lock(log_mutex);
      log << req.method << ' ' << req.path << buf << '\n' << std::flush;
    });

    const auto route = [this](const char* method) {
      return [this, method](const httplib::Request& req, httplib::Response& res) {
        dispatch(method, req, res);
      };
    };
    http.Get(".*", route("GET"));
    http.Post(".*", route("POST"));
    http.Put(".*", route("PUT"));
    http.Patch(".*", route("PATCH"));
    http.Delete(".*", route("DELETE"));
    http.Options(".*", route("OPTIONS"));
  }

  static void method_not_allowed(httplib::Response& res, const std::string& method,
                                 const std::string& allow) {
    res.set_header("Allow", allow);
    send_error(res, 405, "method_not_allowed", method + " is not allowed here; allowed: " + allow);
  }

  void dispatch(const std::string& method_in, const httplib::Request& req, httplib::Response& res) {
    // HEAD is answered as GET (httplib drops the body).
    const std::string method = method_in == "GET" && req.method == "HEAD" ? "GET" : method_in;
    const auto parts = split_path(req.path);
    auto allow = [&](const std::string& allowed) {
      if (allowed.find(method) != std::string::npos) return true;
      method_not_allowed(res, method, allowed);
      return false;
    };
    if (parts.size() < 2 || parts[0] != "v1")
      return send_error(res, 404, "not_found", "no such resource: " + req.path);
    const std::string& what = parts[1];
    if (parts.size() == 2) {
      if (what == "health") {
        if (allow("GET")) health(res);
        return;
      }
      if (what == "version") {
        if (allow("GET"))
          send_json(res, 200, {{"limbmatch_version", LIMBMATCH_VERSION},
                               {"api", "v1"},
                               {"job_format", kJobFormatVersion},
                               {"results_format", kResultsFormatVersion}});
        return;
      }
      if (what == "jobs") {
        if (!allow("GET, POST")) return;
        return method == "GET" ? list_jobs(req, res) : submit(req, res);
      }
      if (what == "coeffs" || what == "modes" || what == "simulate" || what == "validate") {
        if (!allow("POST")) return;
        if (!json_content_type(req))
          return send_error(res, 415, "unsupported_media_type",
                            "the body must be JSON (Content-Type: application/json)");
        return synchronous(what, req, res);
      }
    }
    if (what == "jobs" && parts.size() >= 3 && parts.size() <= 5) {
      const std::string& id = parts[2];
      if (parts.size() == 3) {
        if (!allow("GET, DELETE")) return;
        return method == "GET" ? get_job(id, res) : cancel_job(id, res);
      }
      if (parts.size() == 4 && parts[3] == "results") {
        if (allow("GET")) serve_file(id, "results.json", res);
        return;
      }
      if (parts.size() == 5 && parts[3] == "files") {
        if (allow("GET")) serve_file(id, parts[4], res);
        return;
      }
    }
    send_error(res, 404, "not_found", "no such resource: " + req.path);
  }

  void health(httplib::Response& res) {
    std::size_t queued = 0, active = 0;
    {
      const std::lock_guard lock(mutex);
      queued = queue.size();
      active = running.size();
    }
    send_json(res, 200, {{"status", "ok"},
                         {"queued", queued},
                         {"running", active},
                         {"max_running", options.max_running},
                         {"max_queue", options.max_queue},
                         {"threads_per_job", share}});
  }

  // A JSON body, or an error sent (415, 400).
  std::optional<Json> body_json(const httplib::Request& req, httplib::Response& res,
                                const std::string& source) {
    if (!json_content_type(req)) {
      send_error(res, 415, "unsupported_media_type",
                 "the body must be JSON (Content-Type: application/json)");
      return std::nullopt;
    }
    try {
      return parse_json_text(req.body, source);
    } catch (const InputError& e) {
      send_input_error(res, e, "malformed_json");
      return std::nullopt;
    }
  }

  void submit(const httplib::Request& req, httplib::Response& res) {
    const auto doc = body_json(req, res, "job");
    if (!doc) return;
    Job job;
    try {
      job = parse_job(*doc, "job");
    } catch (const InputError& e) {
      return send_input_error(res, e, "invalid_job");
    }
    const bool force = req.has_param("force") && truthy(req.get_param_value("force"));
    const GridSize grid = grid_size(job, "?force=true");
    const Json estimate = {{"grid_points", grid.points},
                           {"estimated_search_seconds", grid.estimated_seconds},
                           {"job_max_points", grid.max_points},
                           {"service_max_points", options.max_points}};
    if (grid.points > options.max_points)
      return send_error(res, 422, "grid_too_large",
                        "the job's grid has " + std::to_string(grid.points) +
                            " points, more than this service's --max-points " +
                            std::to_string(options.max_points),
                        Json::array({{{"path", "search"},
                                      {"reason", "the grid has " + std::to_string(grid.points) +
                                                     " points; the service takes at most " +
                                                     std::to_string(options.max_points)}}}),
                        {{"estimate", estimate}});
    if (!grid.within && !force)
      return send_error(res, 422, "grid_too_large", grid.message,
                        Json::array({{{"path", "search.max_points"}, {"reason", grid.message}}}),
                        {{"estimate", estimate}});
    JobRecord record;
    record.id = new_run_id();
    record.job = req.body;
    record.force = force;
    record.created = unix_now();
    {
      const std::lock_guard lock(mutex);
      if (stopping)
        return send_error(res, 503, "stopping", "the service is stopping");
      if (queue.size() >= options.max_queue) {
        res.set_header("Retry-After", "1");
        return send_error(res, 429, "queue_full",
                          "the queue holds " + std::to_string(queue.size()) +
                              " jobs, as many as it takes (--max-queue); retry later");
      }
      store.insert(record);  // committed before the 202: the job is never lost
      queue.push_back(record.id);
    }
    wake.notify_all();  // the job threads and run() wait on it
    res.set_header("Location", "/v1/jobs/" + record.id);
    send_json(res, 202, {{"id", record.id}, {"status", "queued"}});
  }

  std::optional<JobRecord> find(const std::string& id, httplib::Response& res) {
    std::optional<JobRecord> r;
    if (valid_id(id)) r = store.get(id);
    if (!r) send_error(res, 404, "not_found", "no job " + (id.size() > 64 ? id.substr(0, 64) + "..." : id));
    return r;
  }

  void get_job(const std::string& id, httplib::Response& res) {
    if (const auto r = find(id, res)) send_json(res, 200, status_json(*r));
  }

  void list_jobs(const httplib::Request& req, httplib::Response& res) {
    std::optional<JobStatus> status;
    std::size_t limit = 50;
    std::int64_t before = 0;
    std::vector<InputProblem> problems;
    if (req.has_param("status")) {
      status = parse_job_status(req.get_param_value("status"));
      if (!status)
        problems.push_back({"status", "must be one of queued, running, done, failed, cancelled, "
                                      "interrupted; got " + req.get_param_value("status")});
    }
    auto integer = [&](const char* name, long long lo, long long hi, long long& out) {
      if (!req.has_param(name)) return;
      const std::string text = req.get_param_value(name);
      try {
        std::size_t used = 0;
        const long long v = std::stoll(text, &used);
        if (used == text.size() && v >= lo && v <= hi) {
          out = v;
          return;
        }
      } catch (const std::exception&) {
      }
      problems.push_back({name, "must be a whole number in [" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + "]; got " + text});
    };
    long long lim = 50, bef = 0;
    integer("limit", 1, 1000, lim);
    integer("before", 1, std::numeric_limits<long long>::max(), bef);
    if (!problems.empty())
      return send_error(res, 400, "bad_parameter", problems_text(problems), problems_json(problems));
    limit = static_cast<std::size_t>(lim);
    before = bef;
    const auto records = store.list(status, limit, before);
    Json jobs = Json::array();
    for (const auto& r : records) jobs.push_back(status_json(r, true));
    Json next = nullptr;
    if (records.size() == limit) {
      next = "/v1/jobs?limit=" + std::to_string(limit) + "&before=" + std::to_string(records.back().seq);
      if (status) next = next.get<std::string>() + "&status=" + to_string(*status);
    }
    send_json(res, 200, {{"jobs", jobs}, {"next", next}});
  }

  void cancel_job(const std::string& id, httplib::Response& res) {
    const auto r = find(id, res);
    if (!r) return;
    std::shared_ptr<RunningJob> job;
    {
      std::unique_lock lock(mutex);
      if (auto it = std::find(queue.begin(), queue.end(), id); it != queue.end()) {
        queue.erase(it);
        store.set_final(id, JobStatus::cancelled, unix_now(),
                        error_object("cancelled", "cancelled by a request while queued").dump(), "");
      } else if (auto run = running.find(id); run != running.end()) {
        // A job's final state is stored before it leaves `running`: one that
        // has finished is not cancelled.
        if (const auto now = store.get(id); now && is_final(now->status))
          return send_error(res, 409, "conflict",
                            std::string("the job is ") + to_string(now->status) +
                                ": only a queued or running job can be cancelled");
        job = run->second;
        job->token.request();
        // The job stops within 0.1 s of work; wait for it a little longer.
        ended.wait_for(lock, std::chrono::seconds(2), [&] { return running.count(id) == 0; });
        // It may have finished its last phase before it saw the request.
        if (const auto now = store.get(id); now && now->status == JobStatus::done)
          return send_error(res, 409, "conflict",
                            "the job finished (done) before it could be cancelled");
      } else {
        const auto now = store.get(id);
        if (now && is_final(now->status))
          return send_error(res, 409, "conflict",
                            std::string("the job is ") + to_string(now->status) +
                                ": only a queued or running job can be cancelled");
      }
    }
    const auto now = store.get(id);
    send_json(res, 200, status_json(*now));
  }

  void serve_file(const std::string& id, const std::string& name, httplib::Response& res) {
    const auto r = find(id, res);
    if (!r) return;
    if (r->status != JobStatus::done)
      return send_error(res, 409, "not_done",
                        std::string("the job is ") + to_string(r->status) +
                            ": its results exist once it is done");
    // Only the files of the job's own published set (its manifest's).
    bool known = name == kManifestName;
    if (!known && !r->summary.empty())
      for (const auto& f : Json::parse(r->summary).value("files", Json::array()))
        if (f.get<std::string>() == name) known = true;
    if (!known) return send_error(res, 404, "not_found", "the job has no file " + name.substr(0, 128));
    std::string content;
    if (!read_whole_file((fs::path(job_dir(id)) / name).string(), content))
      return send_error(res, 500, "internal", "the job's file " + name + " cannot be read");
    set_body(res, 200, std::move(content), content_type_of(name).c_str());
  }

  void synchronous(const std::string& what, const httplib::Request& req, httplib::Response& res) {
    const auto doc = body_json(req, res, what);
    if (!doc) return;
    try {
      if (what == "coeffs") {
        send_json(res, 200, coefficients_json(coefficients(parse_limb_document(*doc, "limb"))));
      } else if (what == "modes") {
        double gravity = 9.81;
        if (req.has_param("gravity")) {
          const std::string text = req.get_param_value("gravity");
          std::string problem;
          try {
            std::size_t used = 0;
            gravity = std::stod(text, &used);
            if (used != text.size()) problem = "must be a number; got " + text;
          } catch (const std::exception&) {
            problem = "must be a number; got " + text;
          }
          if (problem.empty()) problem = gravity_problem(gravity);
          if (!problem.empty()) throw InputError("modes", {{"gravity", problem}});
        }
        send_json(res, 200, modes_json(coefficients(parse_limb_document(*doc, "limb")), gravity));
      } else if (what == "simulate") {
        DynamicsPath path = DynamicsPath::bodies;
        if (req.has_param("path")) {
          const std::string p = req.get_param_value("path");
          if (p == "coefficients") path = DynamicsPath::coefficients;
          else if (p != "bodies")
            throw InputError("simulate", {{"path", "must be bodies or coefficients; got " + p}});
        }
        Diagnostics diag;
        const SimulationFile input = parse_simulation(*doc, diag);
        diag.throw_if_any("simulation");
        const SimResult result = simulate(input.limb, input.scenario, path, &sync_cancel);
        if (result.status == SimStatus::cancelled)
          return send_error(res, 503, "stopping", "the service is stopping");
        std::ostringstream out;
        write_simulation_json(out, result, input.scenario, path, 1);
        out << '\n';
        set_body(res, 200, std::move(out).str(), "application/json");
      } else {  // validate
        const Job job = parse_job(*doc, "job");
        send_json(res, 200, validation_json(job, "?force=true"));
      }
    } catch (const InputError& e) {
      send_input_error(res, e, what == "validate" ? "invalid_job" : "invalid_input");
    }
  }
};

Service::Service(ServiceOptions options) {
  if (options.data_dir.empty()) throw std::invalid_argument("a data directory is required (--data)");
  if (!is_loopback(options.host) && options.token.empty())
    throw std::invalid_argument("binding to " + options.host +
                                ", beyond loopback, requires a token (--token-file)");
  if (options.max_running < 1) throw std::invalid_argument("--max-running must be at least 1");
  impl_ = std::make_unique<Impl>(std::move(options));
}

Service::~Service() = default;

int Service::port() const { return impl_->bound_port; }

bool Service::run() {
  Impl& s = *impl_;
  {
    const std::lock_guard lock(s.mutex);
    if (s.stopping) return true;
    for (int i = 0; i < s.options.max_running; ++i) s.workers.emplace_back([&s] { s.worker_loop(); });
  }
  // The listener on a thread of its own: stop() ends it, and a connection
  // thread that lingers (a client that stalls mid-request) cannot hold up
  // the exit.
  struct Done {
    std::mutex mutex;
    std::condition_variable cv;
    bool done = false;
  };
  auto done = std::make_shared<Done>();
  std::thread listener([&s, done] {
    s.http.listen_after_bind();
    const std::lock_guard lock(done->mutex);
    done->done = true;
    done->cv.notify_all();
  });
  {
    std::unique_lock lock(s.mutex);
    s.wake.wait(lock, [&] { return s.stopping; });
  }
  for (auto& w : s.workers) w.join();
  s.workers.clear();
  bool clean = false;
  {
    std::unique_lock lock(done->mutex);
    clean = done->cv.wait_for(lock, std::chrono::milliseconds(300), [&] { return done->done; });
  }
  if (clean) {
    listener.join();
  } else {
    listener.detach();
  }
  return clean;
}

void Service::stop() {
  Impl& s = *impl_;
  {
    const std::lock_guard lock(s.mutex);
    s.stopping = true;
    for (auto& [id, job] : s.running) {
      job->shutdown = true;
      job->token.request();
    }
  }
  s.sync_cancel.request();
  s.wake.notify_all();
  s.ended.notify_all();
  s.http.stop();
}

}  // namespace limbmatch::service
