#include "tests/reliability/raw_http2.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace samp::reliability {
namespace {

// RFC 9113: frame types and flags used here.
constexpr uint8_t kData = 0x0, kHeaders = 0x1, kSettings = 0x4, kPing = 0x6;
constexpr uint8_t kEndStream = 0x1, kAck = 0x1, kEndHeaders = 0x4;
constexpr uint16_t kInitialWindowSize = 0x4;

void PutBigEndian(uint64_t value, int bytes, std::string* out) {
  for (int i = bytes - 1; i >= 0; --i) out->push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

std::string Frame(uint8_t type, uint8_t flags, uint32_t stream, std::string_view payload) {
  std::string frame;
  PutBigEndian(payload.size(), 3, &frame);
  frame.push_back(static_cast<char>(type));
  frame.push_back(static_cast<char>(flags));
  PutBigEndian(stream & 0x7fffffffu, 4, &frame);
  frame.append(payload);
  return frame;
}

// An HPACK "literal header field without indexing, new name" with both
// strings shorter than 127 bytes (one-byte lengths, no Huffman coding).
void PutHeader(std::string_view name, std::string_view value, std::string* block) {
  block->push_back('\0');
  block->push_back(static_cast<char>(name.size()));
  block->append(name);
  block->push_back(static_cast<char>(value.size()));
  block->append(value);
}

}  // namespace

NeverReadingCall::~NeverReadingCall() {
  if (fd_ >= 0) close(fd_);
}

absl::Status NeverReadingCall::SendAll(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return absl::UnavailableError(absl::StrCat("send: ", std::strerror(errno)));
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return absl::OkStatus();
}

absl::Status NeverReadingCall::Start(int port, std::string_view method, std::string_view request,
                                     int settle_ms) {
  fd_ = socket(AF_INET, SOCK_STREAM, 0);
  if (fd_ < 0) return absl::InternalError(absl::StrCat("socket: ", std::strerror(errno)));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    return absl::UnavailableError(absl::StrCat("connect: ", std::strerror(errno)));
  }
  std::string out = "PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n";
  std::string settings;
  PutBigEndian(kInitialWindowSize, 2, &settings);
  PutBigEndian(0, 4, &settings);  // the server may send no DATA on any stream
  out += Frame(kSettings, 0, 0, settings);
  std::string headers;
  PutHeader(":method", "POST", &headers);
  PutHeader(":scheme", "http", &headers);
  PutHeader(":path", method, &headers);
  PutHeader(":authority", absl::StrCat("127.0.0.1:", port), &headers);
  PutHeader("content-type", "application/grpc", &headers);
  PutHeader("te", "trailers", &headers);
  out += Frame(kHeaders, kEndHeaders, 1, headers);
  std::string message(1, '\0');  // not compressed
  PutBigEndian(request.size(), 4, &message);
  message.append(request);
  out += Frame(kData, kEndStream, 1, message);
  if (absl::Status sent = SendAll(out); !sent.ok()) return sent;

  // A moment of good manners: acknowledge SETTINGS and PINGs.
  std::string in;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(settle_ms);
  while (std::chrono::steady_clock::now() < until) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 20) <= 0) continue;
    char buffer[4096];
    const ssize_t n = recv(fd_, buffer, sizeof(buffer), 0);
    if (n <= 0) return absl::UnavailableError("the server closed the connection");
    in.append(buffer, static_cast<size_t>(n));
    while (in.size() >= 9) {
      const size_t length = (static_cast<uint8_t>(in[0]) << 16) |
                            (static_cast<uint8_t>(in[1]) << 8) | static_cast<uint8_t>(in[2]);
      if (in.size() < 9 + length) break;
      const uint8_t type = static_cast<uint8_t>(in[3]);
      const uint8_t flags = static_cast<uint8_t>(in[4]);
      const std::string_view payload(in.data() + 9, length);
      if (type == kSettings && !(flags & kAck)) {
        if (absl::Status s = SendAll(Frame(kSettings, kAck, 0, "")); !s.ok()) return s;
      } else if (type == kPing && !(flags & kAck)) {
        if (absl::Status s = SendAll(Frame(kPing, kAck, 0, payload)); !s.ok()) return s;
      }
      in.erase(0, 9 + length);
    }
  }
  return absl::OkStatus();
}

}  // namespace samp::reliability
