// Output files appear whole or not at all: content goes to a temporary file beside the
// target, which is renamed over it once complete.
#pragma once

#include <string>

namespace binpick::eval {

/// Writes `content` to `path` atomically. Throws std::runtime_error naming the path if
/// the folder is missing or unwritable.
void WriteFileAtomically(const std::string& path, const std::string& content);

/// Reads a whole file. Throws core::InputError naming the path if it cannot be read.
std::string ReadFileOrThrow(const std::string& path);

}  // namespace binpick::eval
