// `samp demo`: the service's scenario end to end, against a running server.
#ifndef SAMP_CLIENT_CLI_DEMO_H_
#define SAMP_CLIENT_CLI_DEMO_H_

#include <ostream>
#include <string>

#include "samp/client/client.h"

namespace samp::cli {

// Builds the demo room from the furniture library at `library_path`, uploads
// it (inline triangles) twice to show that the id is a content hash, and
// plans paths: room centre -> sofa, -> bed, -> L-shaped sofa (goals at seat
// height over each object's centre), between the free floor nearest two
// opposite corners, into the largest table (reached next to it), and to a
// goal outside the room (the server must answer INVALID_ARGUMENT). Writes
// what it does to `out`, errors to `err`. Returns the exit status: 0, or 1
// when the library cannot be read or a call fails unexpectedly.
int RunDemo(client::Client& client, const std::string& library_path, std::ostream& out,
            std::ostream& err);

}  // namespace samp::cli

#endif  // SAMP_CLIENT_CLI_DEMO_H_
