#include "server/deferred_call.h"

namespace samp::server {

class DeferredCall::Reactor : public grpc::ServerUnaryReactor {
 public:
  explicit Reactor(std::shared_ptr<DeferredCall> call) : call_(std::move(call)) {}

  void OnCancel() override { call_->OnCancel(); }
  // gRPC is done with the call; the worker may still hold `call_`, which no
  // longer points back here.
  void OnDone() override { delete this; }

 private:
  const std::shared_ptr<DeferredCall> call_;
};

std::pair<grpc::ServerUnaryReactor*, std::shared_ptr<DeferredCall>> DeferredCall::Create(
    google::protobuf::Message* response) {
  std::shared_ptr<DeferredCall> call(new DeferredCall(response));
  auto* reactor = new Reactor(call);
  {
    absl::MutexLock lock(&call->mu_);
    call->reactor_ = reactor;
  }
  return {reactor, call};
}

bool DeferredCall::BeginWork() {
  absl::MutexLock lock(&mu_);
  if (state_ != State::kPending) return false;
  state_ = State::kWorking;
  return true;
}

bool DeferredCall::Finish(const grpc::Status& status, const google::protobuf::Message* response) {
  grpc::ServerUnaryReactor* reactor;
  {
    absl::MutexLock lock(&mu_);
    if (state_ == State::kFinished) return false;
    if (status.ok() && response != nullptr) response_->CopyFrom(*response);
    state_ = State::kFinished;
    reactor = reactor_;
    reactor_ = nullptr;
  }
  // Outside the lock: gRPC may run OnDone (which deletes the reactor) on
  // another thread as soon as Finish is called.
  reactor->Finish(status);
  return true;
}

bool DeferredCall::Wanted() const {
  absl::MutexLock lock(&mu_);
  return state_ != State::kFinished && !cancelled_;
}

void DeferredCall::OnCancel() {
  grpc::ServerUnaryReactor* reactor;
  {
    absl::MutexLock lock(&mu_);
    cancelled_ = true;
    // A working call still has a worker reading its request; it finishes the
    // call itself (and gRPC drops the late answer).
    if (state_ != State::kPending) return;
    state_ = State::kFinished;
    reactor = reactor_;
    reactor_ = nullptr;
  }
  reactor->Finish(grpc::Status(grpc::StatusCode::CANCELLED, "call cancelled before it ran"));
}

}  // namespace samp::server
