// `samp step`: one character in the demo room running the commands given
// on the command line, its motion written as BVH.
#ifndef SAMP_CLIENT_CLI_STEP_H_
#define SAMP_CLIENT_CLI_STEP_H_

#include <ostream>

#include "client/cli/args.h"
#include "samp/client/client.h"

namespace samp::cli {

// Builds the demo room from args.library, uploads it, creates a session
// (args.session), runs args.commands in order (each for its own frame
// budget or args.frames) and prints for each its plan, phases and outcome
// to `out`; then writes every streamed frame to args.out as BVH (and the top
// view to args.top_view when given) and closes the session. A failed task
// is reported and the next command still runs. Returns the exit status: 0,
// or 1 (printed to `err`) when the library cannot be read, a call fails or
// a file cannot be written (what was streamed before a failed call is
// still written).
int RunStep(client::Client& client, const StepArgs& args, std::ostream& out, std::ostream& err);

}  // namespace samp::cli

#endif  // SAMP_CLIENT_CLI_STEP_H_
