// `samp demo`: the service's scenario end to end, against a running server.
#ifndef SAMP_CLIENT_CLI_DEMO_H_
#define SAMP_CLIENT_CLI_DEMO_H_

#include <ostream>
#include <string>

#include "client/cli/args.h"
#include "samp/client/client.h"

namespace samp::cli {

// Builds the demo room from the furniture library at args.library, uploads
// it (inline triangles) twice to show that the id is a content hash, and
// plans paths: room centre -> sofa, -> bed, -> L-shaped sofa (goals at seat
// height over each object's centre), between the free floor nearest two
// opposite corners, into the largest table (reached next to it), and to a
// goal outside the room (the server must answer INVALID_ARGUMENT).
//
// Then the motion: a character (seed args.seed) starts on the free floor
// near the room corner from which the path to the sofa turns most (facing
// its first leg), GoalNet samples goals on the sofa, and
// the character walks to the sofa and sits on the first goal, stands up,
// walks to the bed and lies down on a goal the server samples; each step
// streamed as fast as possible with a task budget of 180 s of motion. The whole
// motion goes to args.out_dir/demo.bvh, a top view (footprints, planned
// paths, goals, the root trajectory coloured by phase) to
// args.out_dir/top_view.png (the folder is created); each step's phases,
// duration and outcome are printed. A failed task is reported and the
// next step still runs; it does not change the exit status.
//
// Writes what it does to `out`, errors to `err`. Returns the exit status:
// 0, or 1 when the library cannot be read, a call fails unexpectedly or an
// output cannot be written.
int RunDemo(client::Client& client, const DemoArgs& args, std::ostream& out, std::ostream& err);

}  // namespace samp::cli

#endif  // SAMP_CLIENT_CLI_DEMO_H_
