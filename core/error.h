#pragma once
// hopperflow::Error — the one exception type that reaches main(). Its message
// is complete and user-facing: it names the file, the key or line, and what
// is wrong (e.g. "scenes/x.toml:12: key 'hopper.openng' is not known (did you
// mean 'hopper.opening'?)"). Only main() turns it into an exit code.
#include <stdexcept>
#include <string>

namespace hopperflow {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace hopperflow
