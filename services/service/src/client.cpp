#include "gtamp/service/client.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <set>
#include <thread>

#include "gtamp/service/protocol.hpp"

namespace gtamp::service {

using Clock = std::chrono::steady_clock;

namespace {

/// The reply in `e`; nothing (with a warning) for a kind or status this client does not know.
std::optional<Reply> parse_reply(const Envelope& e) {
  const auto kind = parse<ReplyKind>(e.kind());
  const auto status = parse<ReplyStatus>(e.status());
  if (!kind || !status) {
    spdlog::warn("client: reply about {} with the unknown kind '{}' or status '{}'; dropped", e.problem_id(), e.kind(),
                 e.status());
    return std::nullopt;
  }
  return Reply{*kind, *status, e.problem_id(), e.message(), payload(e)};
}

}  // namespace

Client::Client(Participant& participant)
    : participant_(participant),
      id_("client-" + random_id()),
      submit_(participant, topic::kSubmit, kStream),
      control_(participant, topic::kControl, kStream) {
  reader_ =
      std::make_unique<Reader<Envelope>>(participant, topic::kReplies, kStream, [this](Envelope&& e) { on_reply(e); });
  keeper_ = std::thread([this] { keep(); });
}

void Client::on_reply(const Envelope& e) {
  if (e.target() != id_) return;
  auto reply = parse_reply(e);
  std::lock_guard lock(mutex_);
  if (!mine_.count(e.problem_id())) {
    spdlog::warn("client: a reply about problem '{}', which this client did not submit or ask about; ignored",
                 e.problem_id());
    return;
  }
  unanswered_.erase(e.problem_id());
  if (auto it = open_.find(e.problem_id()); it != open_.end()) it->second.heard = Clock::now();
  if (!reply) return;
  if (reply->kind == ReplyKind::kRenewAck) {
    if (reply->status == ReplyStatus::kUnknownProblem) {  // a master that never heard of it: send it again
      if (auto it = open_.find(e.problem_id()); it != open_.end()) it->second.resend_now = true;
    }
    return;
  }
  // A second final reply or a late "accepted" answers a re-sent submission: dropped.
  const bool ends_problem = is_final(reply->kind);
  if (finished_.count(reply->problem_id) && (ends_problem || reply->kind == ReplyKind::kAccepted)) return;
  if (ends_problem) {
    finished_.insert(reply->problem_id);
    open_.erase(reply->problem_id);
  }
  replies_.push_back(std::move(*reply));
  changed_.notify_all();
}

Client::~Client() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  keeper_.join();
  reader_.reset();
}

void Client::keep() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    changed_.wait_for(lock, std::chrono::milliseconds(250));
    if (stopping_) return;
    const auto now = Clock::now();
    std::vector<Envelope> renew, resend;
    for (auto& [id, o] : open_) {
      if (now - o.renewed >= std::chrono::duration<double>(kRenewPeriodS)) {
        Envelope e;
        e.problem_id(id);
        e.kind(to_string(ControlKind::kRenew));
        e.sender(id_);
        renew.push_back(std::move(e));
        o.renewed = now;
      }
      const auto silence = std::chrono::duration<double>(kResendSilenceS);
      if (o.resend_now || (now - o.heard >= silence && now - o.resent >= silence)) {
        resend.push_back(o.submission);
        o.resent = now;
        o.resend_now = false;
      }
    }
    lock.unlock();
    for (const auto& e : renew) control_.write(e);
    for (const auto& e : resend) {
      spdlog::debug("client: nothing heard about {} for {:.0f} s; sending it again", e.problem_id(), kResendSilenceS);
      submit_.write(e);
    }
    lock.lock();
  }
}

bool Client::wait_for_master(double seconds) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (Clock::now() < until) {
    if (submit_.matched() > 0 && control_.matched() > 0 && reader_->matched() > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::string Client::send(const std::string& name, SubmitKind kind, const std::string& bytes, bool detached) {
  Envelope e;
  e.problem_id(name.substr(0, 24) + "-" + random_id());
  for (char& c : e.problem_id())
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  e.kind(to_string(kind));
  e.sender(id_);
  if (detached) e.message("detached");
  set_payload(e, bytes);
  {
    std::lock_guard lock(mutex_);
    unanswered_[e.problem_id()] = e;
    mine_.insert(e.problem_id());
    const auto now = Clock::now();
    open_[e.problem_id()] = Open{e, now, now, now, false};
  }
  submit_.write(e);
  return e.problem_id();
}

std::string Client::submit(const proto::SubmitRequest& request, bool detached) {
  return send(request.problem().name(), SubmitKind::kProblem, request.SerializeAsString(), detached);
}

std::string Client::submit_navigation(const proto::NavigationJob& job, bool detached) {
  return send(job.problem().name(), SubmitKind::kNavigation, job.SerializeAsString(), detached);
}

std::optional<Reply> Client::next_reply(const std::string& problem, double seconds) {
  std::unique_lock lock(mutex_);
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  auto resend = Clock::now() + std::chrono::seconds(1);
  for (;;) {
    for (auto it = replies_.begin(); it != replies_.end(); ++it)
      if (it->problem_id == problem) {
        Reply r = std::move(*it);
        replies_.erase(it);
        return r;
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

std::optional<Reply> Client::wait(const std::string& problem, double seconds,
                                  const std::function<void(const Reply&)>& on_progress) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  for (;;) {
    const double left = std::chrono::duration<double>(until - Clock::now()).count();
    if (left <= 0) return std::nullopt;
    auto r = next_reply(problem, left);
    if (!r) return std::nullopt;
    if (is_final(r->kind)) return r;
    if (on_progress) on_progress(*r);
  }
}

std::optional<Reply> Client::request(const std::string& problem, ControlKind kind, ReplyKind answer, double seconds) {
  Envelope e;
  e.problem_id(problem);
  e.kind(to_string(kind));
  e.sender(id_);
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  std::unique_lock lock(mutex_);
  mine_.insert(problem);
  for (;;) {
    // Re-sent each second: a sample lost on the wire is recovered by the reliable writer
    // only while this process lives, and a control request may be the last thing it does.
    lock.unlock();
    control_.write(e);
    lock.lock();
    const auto resend = std::min(until, Clock::now() + std::chrono::seconds(1));
    for (;;) {
      for (auto it = replies_.begin(); it != replies_.end(); ++it)
        if (it->kind == answer && it->problem_id == problem) {
          Reply r = std::move(*it);
          replies_.erase(it);
          return r;
        }
      if (changed_.wait_until(lock, resend) == std::cv_status::timeout) break;
    }
    if (Clock::now() >= until) return std::nullopt;
  }
}

std::optional<proto::StatusReply> Client::status(const std::string& problem, double seconds) {
  auto r = request(problem, ControlKind::kStatus, ReplyKind::kStatus, seconds);
  if (!r) return std::nullopt;
  proto::StatusReply s;
  s.ParseFromString(r->payload);
  return s;
}

std::optional<Reply> Client::result(const std::string& problem, double seconds) {
  return request(problem, ControlKind::kResult, ReplyKind::kResult, seconds);
}

std::optional<Reply> Client::cancel(const std::string& problem, double seconds) {
  return request(problem, ControlKind::kCancel, ReplyKind::kCancelAck, seconds);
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
