// The flag syntax of the studio's commands (`samp-studio record | check |
// sheet | realism | parametric`): "--name=value".
//
// Thread safety: a pure function.
#ifndef SAMP_STUDIO_COMMAND_FLAGS_H_
#define SAMP_STUDIO_COMMAND_FLAGS_H_

#include <optional>
#include <string>
#include <string_view>

namespace samp::studio {

// The value of `arg` when it is "--<name>=<value>" (possibly empty);
// nullopt for anything else.
inline std::optional<std::string> FlagValue(const std::string& arg, std::string_view name) {
  const std::string prefix = "--" + std::string(name) + "=";
  if (arg.rfind(prefix, 0) != 0) return std::nullopt;
  return arg.substr(prefix.size());
}

}  // namespace samp::studio

#endif  // SAMP_STUDIO_COMMAND_FLAGS_H_
