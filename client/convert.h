// Conversions between the client's plain types and the samp.v1 wire messages.
// Internal to the library: nothing here is exported.
#ifndef SAMP_CLIENT_CONVERT_H_
#define SAMP_CLIENT_CONVERT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "grpcpp/support/status.h"
#include "samp/client/client.h"
#include "samp/v1/samp.pb.h"

namespace samp::client::internal {

// Copies every field of `scene` (mesh data included) into `request`.
void ToProto(const SceneSpec& scene, v1::SetSceneRequest* request);

void ToProto(const std::string& scene_id, const Vec3& start, const Vec3& goal, const Agent& agent,
             v1::PlanPathRequest* request);

void ToProto(const std::string& scene_id, const SessionOptions& options,
             v1::CreateSessionRequest* request);
void ToProto(const std::string& scene_id, const std::string& object_id, Action action,
             uint32_t count, uint64_t seed, v1::SampleGoalsRequest* request);
// Continue leaves request->command unset.
void ToProto(const std::string& session_id, const Command& command, uint32_t frame_budget,
             Pacing pacing, v1::StepFramesRequest* request);

SceneInfo FromProto(const v1::SetSceneResponse& response);
SessionInfo FromProto(const v1::CreateSessionResponse& response);
Path FromProto(const v1::PlanPathResponse& response);
std::vector<Goal> FromProto(const v1::SampleGoalsResponse& response);
Skeleton FromProto(const v1::Skeleton& skeleton);
TaskPlan FromProto(const v1::TaskPlan& plan);
Frame FromProto(const v1::Frame& frame);
StreamEnd FromProto(const v1::StreamEnd& end);

// A non-OK gRPC status as an Error; codes outside the known set become
// kUnknown (the message is kept).
Error FromStatus(const grpc::Status& status);

}  // namespace samp::client::internal

#endif  // SAMP_CLIENT_CONVERT_H_
