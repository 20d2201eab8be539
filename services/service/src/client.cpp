#include "gtamp/service/client.hpp"

#include <chrono>
#include <map>
#include <set>
#include <thread>

#include "gtamp/service/protocol.hpp"

namespace gtamp::service {

using Clock = std::chrono::steady_clock;

bool is_final(const Envelope& r) {
  return r.kind() == "plan" || r.kind() == "no_plan" || r.kind() == "error" || r.kind() == "cancelled";
}

Client::Client(Participant& participant)
    : participant_(participant),
      id_("client-" + random_id()),
      submit_(participant, topic::kSubmit, kStream),
      control_(participant, topic::kControl, kStream) {
  reader_ = std::make_unique<Reader<Envelope>>(participant, topic::kReplies, kStream, [this](Envelope&& e) {
    if (e.target() != id_) return;
    std::lock_guard lock(mutex_);
    unanswered_.erase(e.problem_id());
    // A second final reply or a late "accepted" answers a re-sent submission: dropped.
    if (finished_.count(e.problem_id()) && (is_final(e) || e.kind() == "accepted")) return;
    if (is_final(e)) finished_.insert(e.problem_id());
    replies_.push_back(std::move(e));
    changed_.notify_all();
  });
}

Client::~Client() { reader_.reset(); }

bool Client::wait_for_master(double seconds) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (Clock::now() < until) {
    if (submit_.matched() > 0 && control_.matched() > 0 && reader_->matched() > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::string Client::send(const std::string& name, const std::string& kind, const std::string& bytes) {
  Envelope e;
  e.problem_id(name.substr(0, 24) + "-" + random_id());
  for (char& c : e.problem_id())
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  e.kind(kind);
  e.sender(id_);
  set_payload(e, bytes);
  {
    std::lock_guard lock(mutex_);
    unanswered_[e.problem_id()] = e;
  }
  submit_.write(e);
  return e.problem_id();
}

std::string Client::submit(const proto::SubmitRequest& request) {
  return send(request.problem().name(), "submit", request.SerializeAsString());
}

std::string Client::submit_navigation(const proto::NavigationJob& job) {
  return send(job.problem().name(), "submit_nav", job.SerializeAsString());
}

std::optional<Envelope> Client::next_reply(const std::string& problem, double seconds) {
  std::unique_lock lock(mutex_);
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  auto resend = Clock::now() + std::chrono::seconds(1);
  for (;;) {
    for (auto it = replies_.begin(); it != replies_.end(); ++it)
      if (it->problem_id() == problem) {
        Envelope e = std::move(*it);
        replies_.erase(it);
        return e;
      }
    if (Clock::now() >= until) return std::nullopt;
    if (Clock::now() >= resend) {
      if (auto it = unanswered_.find(problem); it != unanswered_.end()) {
        const Envelope again = it->second;
        lock.unlock();
        submit_.write(again);
        lock.lock();
      }
      resend = Clock::now() + std::chrono::seconds(1);
    }
    changed_.wait_until(lock, std::min(until, resend));
  }
}

std::optional<Envelope> Client::wait(const std::string& problem, double seconds,
                                     const std::function<void(const Envelope&)>& on_progress) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  for (;;) {
    const double left = std::chrono::duration<double>(until - Clock::now()).count();
    if (left <= 0) return std::nullopt;
    auto r = next_reply(problem, left);
    if (!r) return std::nullopt;
    if (is_final(*r)) return r;
    if (on_progress) on_progress(*r);
  }
}

std::optional<Envelope> Client::request(const std::string& problem, const std::string& kind,
                                       const std::set<std::string>& answers, double seconds) {
  Envelope e;
  e.problem_id(problem);
  e.kind(kind);
  e.sender(id_);
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  std::unique_lock lock(mutex_);
  for (;;) {
    // Re-sent each second: a sample lost on the wire is recovered by the reliable writer
    // only while this process lives, and a control request may be the last thing it does.
    lock.unlock();
    control_.write(e);
    lock.lock();
    const auto resend = std::min(until, Clock::now() + std::chrono::seconds(1));
    for (;;) {
      for (auto it = replies_.begin(); it != replies_.end(); ++it)
        if (answers.count(it->kind()) && it->problem_id() == problem) {
          Envelope r = std::move(*it);
          replies_.erase(it);
          return r;
        }
      if (changed_.wait_until(lock, resend) == std::cv_status::timeout) break;
    }
    if (Clock::now() >= until) return std::nullopt;
  }
}

std::optional<proto::StatusReply> Client::status(const std::string& problem, double seconds) {
  auto r = request(problem, "status", {"status"}, seconds);
  if (!r) return std::nullopt;
  proto::StatusReply s;
  s.ParseFromString(payload(*r));
  return s;
}

std::optional<Envelope> Client::cancel(const std::string& problem, double seconds) {
  return request(problem, "cancel", {"cancel_ack"}, seconds);
}

std::vector<WorkerStatus> Client::workers(double seconds) {
  std::mutex m;
  std::map<std::string, WorkerStatus> seen;
  {
    Reader<WorkerStatus> reader(participant_, topic::kWorkers, kState, [&](WorkerStatus&& s) {
      std::lock_guard lock(m);
      seen[s.worker_id()] = std::move(s);
    });
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  }
  std::vector<WorkerStatus> out;
  for (auto& [id, s] : seen) out.push_back(std::move(s));
  return out;
}

}  // namespace gtamp::service
