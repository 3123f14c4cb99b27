// The `samp` tool's output: one "key: value" per line so that people and
// scripts (the end-to-end test) read the same text.
#ifndef SAMP_CLIENT_CLI_PRINT_H_
#define SAMP_CLIENT_CLI_PRINT_H_

#include <ostream>
#include <string>

#include "samp/client/client.h"

namespace samp::cli {

// "(x, y, z)" with millimetre precision.
std::string FormatVec3(const client::Vec3& v);

void PrintSceneInfo(const client::SceneInfo& info, std::ostream& out);
void PrintRepair(const client::RepairReport& report, std::ostream& out);
// Every waypoint, then length, partial and goal_distance.
void PrintPath(const client::Path& path, std::ostream& out);
// "error: CODE: message".
void PrintError(const client::Error& error, std::ostream& out);

}  // namespace samp::cli

#endif  // SAMP_CLIENT_CLI_PRINT_H_
