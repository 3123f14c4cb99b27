// A client that speaks just enough HTTP/2 by hand to do what a gRPC library
// never does: open a gRPC call and then never read its responses. It sends
// the connection preface, a SETTINGS frame with a zero initial stream
// window (so the server may send no DATA at all), and one call's HEADERS
// (HPACK literals, no Huffman) and DATA; it answers the server's first
// SETTINGS and PINGs for a moment, so that the server sees a well-behaved
// peer, and then stops reading the socket for good.
//
// Test-only; blocking sockets; not thread-safe.
#ifndef SAMP_TESTS_RELIABILITY_RAW_HTTP2_H_
#define SAMP_TESTS_RELIABILITY_RAW_HTTP2_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "absl/status/status.h"

namespace samp::reliability {

class NeverReadingCall {
 public:
  NeverReadingCall() = default;
  ~NeverReadingCall();  // closes the connection
  NeverReadingCall(const NeverReadingCall&) = delete;
  NeverReadingCall& operator=(const NeverReadingCall&) = delete;

  // Connects to 127.0.0.1:`port` and starts a call of `method` (e.g.
  // "/samp.v1.MotionService/StepFrames") with `request` (a serialized
  // protobuf message), then answers the server's frames for `settle_ms`.
  absl::Status Start(int port, std::string_view method, std::string_view request,
                     int settle_ms = 200);

 private:
  absl::Status SendAll(std::string_view bytes);
  int fd_ = -1;
};

}  // namespace samp::reliability

#endif  // SAMP_TESTS_RELIABILITY_RAW_HTTP2_H_
