#include "gtamp/core/deadline.hpp"

#include <algorithm>

namespace gtamp {

Deadline Deadline::in(double seconds, CancelToken token) {
  const auto delta = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(0.0, seconds)));
  return Deadline(Clock::now() + delta, std::move(token));
}

double Deadline::remaining() const {
  if (token_.cancelled()) return 0.0;
  if (at_ == Clock::time_point::max()) return 1e9;
  return std::max(0.0, std::chrono::duration<double>(at_ - Clock::now()).count());
}

Deadline Deadline::capped(double seconds) const {
  const Deadline other = in(seconds, token_);
  return other.at_ < at_ ? other : *this;
}

}  // namespace gtamp
