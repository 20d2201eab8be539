#pragma once
/// Deadlines and cancellation for long computations.
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>

namespace gtamp {

/// A shared cancellation flag: copies observe the same flag.
class CancelToken {
 public:
  CancelToken() : flag_(std::make_shared<std::atomic<bool>>(false)) {}
  void cancel() const { flag_->store(true, std::memory_order_relaxed); }
  bool cancelled() const { return flag_->load(std::memory_order_relaxed); }

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

/// A point in steady time after which work should stop, optionally tied to a token.
class Deadline {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never expires (unless the token is cancelled).
  static Deadline never(CancelToken token = {}) { return Deadline(Clock::time_point::max(), std::move(token)); }
  /// Expires `seconds` from now.
  static Deadline in(double seconds, CancelToken token = {});

  Deadline(Clock::time_point at, CancelToken token) : at_(at), token_(std::move(token)) {}

  bool expired() const { return cancelled() || Clock::now() >= at_; }
  /// The token (or the extra token) was cancelled.
  bool cancelled() const { return token_.cancelled() || (extra_ && extra_->cancelled()); }
  /// Seconds left (0 when expired, a large number for never).
  double remaining() const;
  /// The earlier of this deadline and `seconds` from now, with the same token.
  Deadline capped(double seconds) const;
  /// The same deadline, also expired when `extra` is cancelled (e.g. the jobs of one search);
  /// replaces an earlier extra token.
  Deadline also_cancelled_by(CancelToken extra) const;
  const CancelToken& token() const { return token_; }

 private:
  Clock::time_point at_;
  CancelToken token_;
  std::optional<CancelToken> extra_;
};

}  // namespace gtamp
