#include "gtamp/core/deadline.hpp"

#include <algorithm>

namespace gtamp {

Deadline Deadline::in(double seconds, CancelToken token) {
  const auto now = Clock::now();
  // Beyond (half) the clock's range, or infinite: never. Converting such a duration to clock
  // ticks would overflow and give a deadline in the past.
  if (seconds >= 0.5 * std::chrono::duration<double>(Clock::time_point::max() - now).count())
    return Deadline(Clock::time_point::max(), std::move(token));
  const auto delta = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(0.0, seconds)));
  return Deadline(now + delta, std::move(token));
}

double Deadline::remaining() const {
  if (cancelled()) return 0.0;
  if (at_ == Clock::time_point::max()) return 1e9;
  return std::max(0.0, std::chrono::duration<double>(at_ - Clock::now()).count());
}

Deadline Deadline::capped(double seconds) const {
  Deadline other = in(seconds, token_);
  other.extra_ = extra_;
  return other.at_ < at_ ? other : *this;
}

Deadline Deadline::also_cancelled_by(CancelToken extra) const {
  Deadline d = *this;
  d.extra_ = std::move(extra);
  return d;
}

}  // namespace gtamp
