#pragma once
/// The master's persistent job store: one SQLite file holding every accepted problem (its
/// submission bytes, client, times), its state, its best plan so far and its final reply, so
/// that a restarted master resumes unfinished problems and answers for finished ones. Safe
/// to call from several threads (one connection, serialised by a mutex).
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;

namespace gtamp::service {

/// A store that cannot be opened, read or written; `what()` names the file and the cause.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One stored problem. Times are seconds since the Unix epoch (they must survive a restart).
struct StoredProblem {
  std::string id, name, client;
  std::string kind;        ///< the submission's kind text ("submit", "submit_nav")
  std::string submission;  ///< the submission's Protobuf bytes
  bool detached = false;   ///< runs on when its client goes away (no lease)
  int state = 0;           ///< proto::RunState
  int no_plan_reason = 0;  ///< proto::NoPlanReason
  std::string message;
  double submitted_at = 0, updated_at = 0, finished_at = 0;  ///< finished_at 0 = not finished
  int best_steps = 0;
  std::string best;  ///< SearchReport bytes with the best plan so far ("" = none yet)
  /// The final reply, once there is one: its kind and status texts, message and payload.
  std::string final_kind, final_status, final_message, final_payload;
  bool finished() const { return finished_at > 0; }
};

class JobStore {
 public:
  static constexpr int kSchemaVersion = 1;
  /// Opens or creates the store at `path` (":memory:" for one that lives in memory only).
  /// Throws StoreError naming the path when the file cannot be created or written, is not
  /// a store (corrupt, another kind of file), or was written by a newer schema.
  explicit JobStore(const std::string& path);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  const std::string& path() const { return path_; }

  /// Seconds since the Unix epoch, the clock of the store's times.
  static double now();

  /// Records an accepted problem (id, name, kind, submission, client, detached, submitted_at).
  /// A problem already stored under the id is left as it is.
  void put(const StoredProblem& p);
  void set_name(const std::string& id, const std::string& name);
  /// The run's state (proto::RunState), its message and no-plan reason.
  void update_state(const std::string& id, int state, const std::string& message, int no_plan_reason);
  /// The best plan so far: a SearchReport with its plan, and its length in time steps.
  void put_best(const std::string& id, const std::string& report, int steps);
  /// The final reply; marks the problem finished now.
  void finish(const std::string& id, int state, const std::string& message, int no_plan_reason,
              const std::string& final_kind, const std::string& final_status, const std::string& final_message,
              const std::string& final_payload);

  /// Every stored problem, oldest first, without submission, best and final payload bytes.
  std::vector<StoredProblem> list();
  /// The unfinished problems with their submissions, oldest first.
  std::vector<StoredProblem> unfinished();
  /// One problem with all its bytes; nothing for an id not stored.
  std::optional<StoredProblem> get(const std::string& id);
  /// Deletes the problems finished before `before` (Unix seconds); returns how many.
  int delete_finished_before(double before);

 private:
  void exec(const char* sql);
  [[noreturn]] void fail(const std::string& what);
  std::vector<StoredProblem> query(const char* sql, bool with_bytes, const std::string* id);
  std::string path_;
  std::mutex mutex_;
  sqlite3* db_ = nullptr;
};

}  // namespace gtamp::service
