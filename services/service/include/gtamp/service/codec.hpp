#pragma once
/// Conversions between the planning core's types and the Protobuf payloads of the service.
#include "gtamp.pb.h"
#include "gtamp/grounding/grounding.hpp"
#include "gtamp/manipulation/manipulator.hpp"
#include "gtamp/solver/skeleton_mip.hpp"

namespace gtamp::service {

proto::SkeletonMsg skeleton_to_proto(const Skeleton& s);
/// Throws InputError when an action index is outside `graph`.
Skeleton skeleton_from_proto(const proto::SkeletonMsg& m, const Cmtg& graph);

/// The grounded sequence of a plan written by `to_plan`. With `m`, each step's swept volume
/// is rebuilt (robots, carried objects between pick and place, placed objects): what a
/// grounding worker needs of S_fut. Throws InputError naming an unknown robot, object,
/// region or grasp.
GroundedSequence sequence_from_plan(const Scene& scene, const proto::Plan& plan, Manipulator* m);

/// A grounding result as a worker sends it / as the master reads it back (without swept
/// volumes). Throws InputError for an object to relocate that is not a movable object, or
/// what sequence_from_plan() throws.
proto::GroundReply grounding_to_proto(const Scene& scene, const GroundingResult& g);
GroundingResult grounding_from_proto(const Scene& scene, const proto::GroundReply& reply);

/// A problem file as a submission, checked locally first (throws InputError naming file,
/// field and value; its numbers as the master checks them, check_submission_numbers) and
/// with its URDFs inlined.
proto::SubmitRequest read_submission(const std::string& problem_path, double budget_s, bool first);

}  // namespace gtamp::service
