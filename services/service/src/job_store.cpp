#include "gtamp/service/job_store.hpp"

#include <sqlite3.h>

#include <chrono>
#include <initializer_list>
#include <variant>

namespace gtamp::service {
namespace {

constexpr const char* kColumns =
    "id, name, client, kind, detached, state, no_plan_reason, message, submitted_at, updated_at, finished_at, "
    "best_steps, final_kind, final_status, final_message";
constexpr const char* kByteColumns = ", submission, best, final_payload";

/// A prepared statement, finalised with the object.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) stmt_ = nullptr;
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool ok() const { return stmt_ != nullptr; }
  sqlite3_stmt* get() { return stmt_; }

  using Value = std::variant<std::string, double, int>;
  void bind(std::initializer_list<Value> values) {
    int i = 1;
    for (const auto& v : values) {
      if (const auto* s = std::get_if<std::string>(&v))
        sqlite3_bind_blob(stmt_, i, s->data(), static_cast<int>(s->size()), SQLITE_TRANSIENT);
      else if (const auto* d = std::get_if<double>(&v))
        sqlite3_bind_double(stmt_, i, *d);
      else
        sqlite3_bind_int(stmt_, i, std::get<int>(v));
      ++i;
    }
  }
  std::string text(int column) {
    const void* data = sqlite3_column_blob(stmt_, column);
    const int n = sqlite3_column_bytes(stmt_, column);
    return data ? std::string(static_cast<const char*>(data), static_cast<std::size_t>(n)) : std::string();
  }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace

double JobStore::now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void JobStore::fail(const std::string& what) {
  throw StoreError("job store '" + path_ + "': " + what + ": " + (db_ ? sqlite3_errmsg(db_) : "no connection"));
}

void JobStore::exec(const char* sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : sqlite3_errmsg(db_);
    sqlite3_free(error);
    throw StoreError("job store '" + path_ + "': " + message);
  }
}

JobStore::JobStore(const std::string& path) : path_(path) {
  if (path.empty()) throw StoreError("job store: the path is empty");
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError("job store '" + path + "': cannot open or create it: " + message);
  }
  try {
    sqlite3_busy_timeout(db_, 5000);
    if (sqlite3_db_readonly(db_, "main") == 1) throw StoreError("job store '" + path + "': the file is not writable");
    // The first read tells a file that is not a database (corrupt, or another kind of file).
    int version = 0;
    {
      Statement s(db_, "PRAGMA user_version");
      if (!s.ok() || sqlite3_step(s.get()) != SQLITE_ROW) fail("not a job store (unreadable or corrupt)");
      version = sqlite3_column_int(s.get(), 0);
    }
    if (version > kSchemaVersion)
      throw StoreError("job store '" + path + "': schema version " + std::to_string(version) +
                       " is newer than this gtamp's (" + std::to_string(kSchemaVersion) + ")");
    if (path != ":memory:") exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
    if (version == 0) {
      // A new file, or a SQLite database that is not a job store: the table must not exist yet.
      Statement t(db_, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='problems'");
      if (!t.ok() || sqlite3_step(t.get()) != SQLITE_ROW) fail("not a job store (unreadable or corrupt)");
      if (sqlite3_column_int(t.get(), 0) != 0)
        throw StoreError("job store '" + path + "': has a table 'problems' but no schema version; not a job store");
      exec(
          "BEGIN;"
          "CREATE TABLE problems ("
          " id TEXT PRIMARY KEY, name TEXT NOT NULL DEFAULT '', client TEXT NOT NULL DEFAULT '',"
          " kind TEXT NOT NULL, submission BLOB NOT NULL, detached INTEGER NOT NULL DEFAULT 0,"
          " state INTEGER NOT NULL DEFAULT 0, no_plan_reason INTEGER NOT NULL DEFAULT 0,"
          " message TEXT NOT NULL DEFAULT '', submitted_at REAL NOT NULL, updated_at REAL NOT NULL,"
          " finished_at REAL NOT NULL DEFAULT 0, best_steps INTEGER NOT NULL DEFAULT 0,"
          " best BLOB NOT NULL DEFAULT '', final_kind TEXT NOT NULL DEFAULT '',"
          " final_status TEXT NOT NULL DEFAULT '', final_message TEXT NOT NULL DEFAULT '',"
          " final_payload BLOB NOT NULL DEFAULT '');"
          "CREATE INDEX problems_finished ON problems(finished_at);"
          "PRAGMA user_version=1;"
          "COMMIT;");
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

JobStore::~JobStore() { sqlite3_close(db_); }

void JobStore::put(const StoredProblem& p) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "INSERT OR IGNORE INTO problems (id, name, client, kind, submission, detached, state, submitted_at, "
              "updated_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!s.ok()) fail("cannot prepare an insert");
  s.bind({p.id, p.name, p.client, p.kind, p.submission, p.detached ? 1 : 0, p.state, p.submitted_at, p.submitted_at});
  if (sqlite3_step(s.get()) != SQLITE_DONE) fail("cannot store problem " + p.id);
}

void JobStore::set_name(const std::string& id, const std::string& name) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "UPDATE problems SET name = ? WHERE id = ?");
  if (!s.ok()) fail("cannot prepare an update");
  s.bind({name, id});
  if (sqlite3_step(s.get()) != SQLITE_DONE) fail("cannot update problem " + id);
}

void JobStore::update_state(const std::string& id, int state, const std::string& message, int no_plan_reason) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "UPDATE problems SET state = ?, message = ?, no_plan_reason = ?, updated_at = ? WHERE id = ?");
  if (!s.ok()) fail("cannot prepare an update");
  s.bind({state, message, no_plan_reason, now(), id});
  if (sqlite3_step(s.get()) != SQLITE_DONE) fail("cannot update problem " + id);
}

void JobStore::put_best(const std::string& id, const std::string& report, int steps) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "UPDATE problems SET best = ?, best_steps = ?, updated_at = ? WHERE id = ?");
  if (!s.ok()) fail("cannot prepare an update");
  s.bind({report, steps, now(), id});
  if (sqlite3_step(s.get()) != SQLITE_DONE) fail("cannot store the best plan of problem " + id);
}

void JobStore::finish(const std::string& id, int state, const std::string& message, int no_plan_reason,
                      const std::string& final_kind, const std::string& final_status, const std::string& final_message,
                      const std::string& final_payload) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "UPDATE problems SET state = ?, message = ?, no_plan_reason = ?, final_kind = ?, final_status = ?, "
              "final_message = ?, final_payload = ?, updated_at = ?, finished_at = ? WHERE id = ?");
  if (!s.ok()) fail("cannot prepare an update");
  const double t = now();
  s.bind({state, message, no_plan_reason, final_kind, final_status, final_message, final_payload, t, t, id});
  if (sqlite3_step(s.get()) != SQLITE_DONE) fail("cannot store the result of problem " + id);
}

std::vector<StoredProblem> JobStore::query(const char* where, bool with_bytes, const std::string* id) {
  const std::string sql =
      std::string("SELECT ") + kColumns + (with_bytes ? kByteColumns : "") + " FROM problems " + where;
  std::lock_guard lock(mutex_);
  Statement s(db_, sql.c_str());
  if (!s.ok()) fail("cannot prepare a query");
  if (id) s.bind({*id});
  std::vector<StoredProblem> out;
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
    StoredProblem p;
    p.id = s.text(0);
    p.name = s.text(1);
    p.client = s.text(2);
    p.kind = s.text(3);
    p.detached = sqlite3_column_int(s.get(), 4) != 0;
    p.state = sqlite3_column_int(s.get(), 5);
    p.no_plan_reason = sqlite3_column_int(s.get(), 6);
    p.message = s.text(7);
    p.submitted_at = sqlite3_column_double(s.get(), 8);
    p.updated_at = sqlite3_column_double(s.get(), 9);
    p.finished_at = sqlite3_column_double(s.get(), 10);
    p.best_steps = sqlite3_column_int(s.get(), 11);
    p.final_kind = s.text(12);
    p.final_status = s.text(13);
    p.final_message = s.text(14);
    if (with_bytes) {
      p.submission = s.text(15);
      p.best = s.text(16);
      p.final_payload = s.text(17);
    }
    out.push_back(std::move(p));
  }
  if (rc != SQLITE_DONE) fail("cannot read the stored problems");
  return out;
}

std::vector<StoredProblem> JobStore::list() { return query("ORDER BY submitted_at, id", false, nullptr); }

std::vector<StoredProblem> JobStore::unfinished() {
  return query("WHERE finished_at = 0 ORDER BY submitted_at, id", true, nullptr);
}

std::optional<StoredProblem> JobStore::get(const std::string& id) {
  auto rows = query("WHERE id = ?", true, &id);
  if (rows.empty()) return std::nullopt;
  return std::move(rows.front());
}

int JobStore::delete_finished_before(double before) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "DELETE FROM problems WHERE finished_at > 0 AND finished_at < ?");
  if (!s.ok()) fail("cannot prepare a delete");
  s.bind({before});
  if (sqlite3_step(s.get()) != SQLITE_DONE) fail("cannot delete finished problems");
  return sqlite3_changes(db_);
}

}  // namespace gtamp::service
