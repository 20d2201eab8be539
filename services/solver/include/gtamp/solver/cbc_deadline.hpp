#pragma once
/// A CBC event handler that stops branch and bound at the next node once a deadline
/// expires or its token is cancelled (CBC's own time limit covers only the clock). Used
/// by the skeleton MIP and by the Ap2 baseline's task planner; needs CBC's headers.
#include <CbcEventHandler.hpp>

#include "gtamp/core/deadline.hpp"

namespace gtamp {

class CbcDeadlineHandler : public CbcEventHandler {
 public:
  explicit CbcDeadlineHandler(Deadline deadline) : deadline_(std::move(deadline)) {}
  CbcAction event(CbcEvent which) override { return which == node && deadline_.expired() ? stop : noAction; }
  CbcEventHandler* clone() const override { return new CbcDeadlineHandler(*this); }

 private:
  Deadline deadline_;
};

}  // namespace gtamp
