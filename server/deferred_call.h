// A unary call whose answer is computed later on another thread (the worker
// pool), and that a cancellation may end first.
#ifndef SAMP_SERVER_DEFERRED_CALL_H_
#define SAMP_SERVER_DEFERRED_CALL_H_

#include <memory>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "google/protobuf/message.h"
#include "grpcpp/support/server_callback.h"
#include "grpcpp/support/status.h"

namespace samp::server {

// Shared by the call's reactor and whoever answers it; whichever finishes
// first wins, the other's Finish is a no-op. A call starts pending: a
// cancellation (client gone, deadline, server shutdown past its grace)
// finishes it at once with CANCELLED. A worker that reads the request or
// writes the response first calls BeginWork(); from then on the call stays
// open until the worker finishes it, because the request and response are
// gRPC's and live only until the call ends. Thread-safe.
class DeferredCall {
 public:
  // Returns the reactor to hand back to gRPC, and the call. `response` is the
  // call's response message (owned by gRPC).
  static std::pair<grpc::ServerUnaryReactor*, std::shared_ptr<DeferredCall>> Create(
      google::protobuf::Message* response);

  // Pending -> working. False if the call has finished already (cancelled):
  // the caller must then not touch the request or response.
  bool BeginWork();

  // Answers the call unless it has finished already; returns whether it did.
  // When `status` is OK and `response` is not null, the call's response
  // becomes a copy of `response` first.
  bool Finish(const grpc::Status& status, const google::protobuf::Message* response = nullptr);

  // Whether the call still wants an answer: not finished, and not
  // cancelled (a working call stays open after its cancellation, but its
  // client has gone: whatever it waits for may be abandoned).
  bool Wanted() const;

  // The call's response message, to fill in place. Only between a successful
  // BeginWork() and Finish().
  google::protobuf::Message* response() const { return response_; }

 private:
  class Reactor;
  enum class State { kPending, kWorking, kFinished };

  explicit DeferredCall(google::protobuf::Message* response) : response_(response) {}
  void OnCancel();

  google::protobuf::Message* const response_;
  mutable absl::Mutex mu_;
  State state_ ABSL_GUARDED_BY(mu_) = State::kPending;
  bool cancelled_ ABSL_GUARDED_BY(mu_) = false;
  grpc::ServerUnaryReactor* reactor_ ABSL_GUARDED_BY(mu_) = nullptr;  // until Finish
};

}  // namespace samp::server

#endif  // SAMP_SERVER_DEFERRED_CALL_H_
