// Whole-file reads and atomic writes, shared by every layer that writes output files:
// content goes to a temporary file beside the target, which is renamed over it once
// complete, so an output file appears whole or not at all.
#pragma once

#include <string>

namespace binpick::core {

/// Writes `content` to `path` atomically. Throws std::runtime_error naming the path if
/// the folder is missing or unwritable.
void WriteFileAtomically(const std::string& path, const std::string& content);

/// Reads a whole file. Throws InputError naming the path if it cannot be read.
std::string ReadFileOrThrow(const std::string& path);

}  // namespace binpick::core
