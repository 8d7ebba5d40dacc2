// Reading the files a scenario names (the scenario itself, a URDF, a mesh):
// regular files only, up to a size. A FIFO would block the reader forever, a
// device such as /dev/zero never end, and a huge file exhaust memory; each is
// refused by name before anything is read.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace graspopt::internal {

/// What is wrong with an input file: the message has no path in it (the
/// caller names the file its own way), e.g. "is not a regular file, expected a URDF file".
class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The whole file; `expected` ends the messages ("a TOML file", "a URDF file").
std::string read_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& expected);

/// Only the checks (for a reader that opens the file itself, as assimp does).
void check_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& expected);

}  // namespace graspopt::internal
