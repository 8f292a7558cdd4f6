// The engine reports problems by throwing; the app catches, prints one line per problem and
// exits.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace iksph {

// Bad input: a scene, an option or a region that cannot be simulated (exit code 2).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Several mistakes of one input at once (a scene's), one message each; what() has them one a
// line.
class InputErrors : public InputError {
 public:
  explicit InputErrors(std::vector<std::string> messages)
      : InputError(joined(messages)), messages_(std::move(messages)) {}
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  static std::string joined(const std::vector<std::string>& messages) {
    std::string text;
    for (const auto& m : messages)
      text += (text.empty() ? "" : "\n") + m;
    return text;
  }
  std::vector<std::string> messages_;
};

// The run went wrong numerically: a non-finite value, a collapsing time step (exit code 3).
class NumericalFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A broken invariant of the engine itself: a bug, never the user's fault.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace iksph
