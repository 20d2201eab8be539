#pragma once
/// The numbers of a submission, checked before anything else reads it: every floating-point
/// field anywhere in the message (nested, repeated and map values included) must be a finite
/// number within +-kMaxSubmissionNumber, and time budgets (fields named budget_s,
/// time_budget_s, *_timeout_s) must lie in [0, kMaxBudgetS]. A NaN, an infinity, a negative
/// budget or a budget of 1e300 would otherwise reach deadlines and geometry.
#include <google/protobuf/message.h>

#include <string>

namespace gtamp::service {

/// The largest magnitude of any number in a submission.
inline constexpr double kMaxSubmissionNumber = 1e6;
/// The longest time budget a submission may ask for: one week, in seconds.
inline constexpr double kMaxBudgetS = 7 * 24 * 3600.0;

/// Throws InputError(source, field path, message naming the value) for the first bad number,
/// e.g. field "problem.robots[0].home.joint_1" or "budget_s".
void check_submission_numbers(const google::protobuf::Message& message, const std::string& source);

}  // namespace gtamp::service
