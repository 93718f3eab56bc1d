#include "limbmatch/service/job_store.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <limits>
#include <stdexcept>

namespace limbmatch::service {

namespace {

constexpr const char* kStatusNames[] = {"queued", "running", "done", "failed", "cancelled",
                                        "interrupted"};

[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  throw std::runtime_error("job store: " + what + ": " + (db ? sqlite3_errmsg(db) : "no database"));
}

// One prepared statement, finalized on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail(db, sql);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, const std::string& text) {
    check(sqlite3_bind_text(stmt_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Statement& bind(int i, double x) { check(sqlite3_bind_double(stmt_, i, x)); return *this; }
  Statement& bind(int i, std::int64_t x) { check(sqlite3_bind_int64(stmt_, i, x)); return *this; }
  // SQLITE_ROW: true; SQLITE_DONE: false.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail(db_, "step");
  }
  std::string text(int i) const {
    const auto* p = sqlite3_column_text(stmt_, i);
    return p ? std::string(reinterpret_cast<const char*>(p),
                           static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)))
             : std::string();
  }
  double real(int i) const { return sqlite3_column_double(stmt_, i); }
  std::int64_t integer(int i) const { return sqlite3_column_int64(stmt_, i); }

 private:
  void check(int rc) { if (rc != SQLITE_OK) fail(db_, "bind"); }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

void exec(sqlite3* db, const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string m = message ? message : "error";
    sqlite3_free(message);
    throw std::runtime_error(std::string("job store: ") + sql + ": " + m);
  }
}

constexpr const char* kColumns =
    "seq, id, status, job, force, created, started, finished, error, summary";

JobRecord read_record(const Statement& s) {
  JobRecord r;
  r.seq = s.integer(0);
  r.id = s.text(1);
  r.status = parse_job_status(s.text(2)).value_or(JobStatus::interrupted);
  r.job = s.text(3);
  r.force = s.integer(4) != 0;
  r.created = s.real(5);
  r.started = s.real(6);
  r.finished = s.real(7);
  r.error = s.text(8);
  r.summary = s.text(9);
  return r;
}

}  // namespace

const char* to_string(JobStatus s) { return kStatusNames[static_cast<int>(s)]; }

std::optional<JobStatus> parse_job_status(const std::string& text) {
  for (int i = 0; i < 6; ++i)
    if (text == kStatusNames[i]) return static_cast<JobStatus>(i);
  return std::nullopt;
}

bool is_final(JobStatus s) { return s != JobStatus::queued && s != JobStatus::running; }

struct JobStore::Db {
  sqlite3* handle = nullptr;
  ~Db() { sqlite3_close(handle); }
};

JobStore::JobStore(const std::string& data_dir) : db_(std::make_unique<Db>()) {
  std::filesystem::create_directories(data_dir);
  const std::string path = (std::filesystem::path(data_dir) / "jobs.sqlite").string();
  if (sqlite3_open_v2(path.c_str(), &db_->handle,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK)
    fail(db_->handle, "cannot open " + path);
  sqlite3_busy_timeout(db_->handle, 5000);
  exec(db_->handle, "PRAGMA journal_mode=WAL");
  exec(db_->handle, "PRAGMA synchronous=FULL");
  exec(db_->handle,
       "CREATE TABLE IF NOT EXISTS jobs ("
       " seq INTEGER PRIMARY KEY AUTOINCREMENT,"
       " id TEXT NOT NULL UNIQUE,"
       " status TEXT NOT NULL,"
       " job TEXT NOT NULL,"
       " force INTEGER NOT NULL DEFAULT 0,"
       " created REAL NOT NULL,"
       " started REAL NOT NULL DEFAULT 0,"
       " finished REAL NOT NULL DEFAULT 0,"
       " error TEXT NOT NULL DEFAULT '',"
       " summary TEXT NOT NULL DEFAULT '')");
  exec(db_->handle, "CREATE INDEX IF NOT EXISTS jobs_status ON jobs (status, seq)");
  // A service killed while jobs ran: those runs did not finish.
  Statement s(db_->handle,
              "UPDATE jobs SET status = 'interrupted', error = ?1 WHERE status = 'running'");
  s.bind(1, std::string(R"({"code":"interrupted","message":"the service stopped while the job ran"})"));
  s.step();
  interrupted_on_open_ = static_cast<std::size_t>(sqlite3_changes(db_->handle));
}

JobStore::~JobStore() = default;

void JobStore::insert(JobRecord& r) {
  const std::lock_guard lock(mutex_);
  Statement s(db_->handle,
              "INSERT INTO jobs (id, status, job, force, created) VALUES (?1, ?2, ?3, ?4, ?5)");
  s.bind(1, r.id).bind(2, std::string(to_string(r.status))).bind(3, r.job);
  s.bind(4, std::int64_t{r.force ? 1 : 0}).bind(5, r.created);
  s.step();
  r.seq = sqlite3_last_insert_rowid(db_->handle);
}

void JobStore::set_running(const std::string& id, double started) {
  const std::lock_guard lock(mutex_);
  // Not synced (synchronous=NORMAL for this one commit, in WAL mode): it
  // survives kill -9 (the WAL is in the OS's hands), and a power cut can
  // only take it back to queued, from which the job runs again; the job's
  // next commit, synced, carries it to disk. A job starts a sync sooner.
  exec(db_->handle, "PRAGMA synchronous=NORMAL");
  struct Restore {  // FULL again, also when the update throws
    sqlite3* db;
    ~Restore() { sqlite3_exec(db, "PRAGMA synchronous=FULL", nullptr, nullptr, nullptr); }
  } restore{db_->handle};
  Statement s(db_->handle, "UPDATE jobs SET status = 'running', started = ?2 WHERE id = ?1");
  s.bind(1, id).bind(2, started);
  s.step();
}

void JobStore::set_final(const std::string& id, JobStatus status, double finished,
                         const std::string& error, const std::string& summary) {
  const std::lock_guard lock(mutex_);
  Statement s(db_->handle,
              "UPDATE jobs SET status = ?2, finished = ?3, error = ?4, summary = ?5 WHERE id = ?1");
  s.bind(1, id).bind(2, std::string(to_string(status))).bind(3, finished).bind(4, error);
  s.bind(5, summary);
  s.step();
}

std::optional<JobRecord> JobStore::get(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  Statement s(db_->handle, (std::string("SELECT ") + kColumns + " FROM jobs WHERE id = ?1").c_str());
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_record(s);
}

std::vector<JobRecord> JobStore::list(std::optional<JobStatus> status, std::size_t limit,
                                      std::int64_t before) const {
  const std::lock_guard lock(mutex_);
  std::string sql = std::string("SELECT ") + kColumns + " FROM jobs WHERE seq < ?1";
  if (status) sql += " AND status = ?3";
  sql += " ORDER BY seq DESC LIMIT ?2";
  Statement s(db_->handle, sql.c_str());
  s.bind(1, before > 0 ? before : std::numeric_limits<std::int64_t>::max());
  s.bind(2, static_cast<std::int64_t>(limit));
  if (status) s.bind(3, std::string(to_string(*status)));
  std::vector<JobRecord> out;
  while (s.step()) out.push_back(read_record(s));
  return out;
}

std::vector<JobRecord> JobStore::queued() const {
  const std::lock_guard lock(mutex_);
  Statement s(db_->handle,
              (std::string("SELECT ") + kColumns + " FROM jobs WHERE status = 'queued' ORDER BY seq")
                  .c_str());
  std::vector<JobRecord> out;
  while (s.step()) out.push_back(read_record(s));
  return out;
}

}  // namespace limbmatch::service
