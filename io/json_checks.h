// Validation helpers for JSON inputs: every error names the file, the JSON path and the
// offending value, e.g. `scene.json: contours[0].points[3][1]: expected a finite number, got "a"`.
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

namespace binpick::io {

/// Throws core::InputError "<file>: <path>: <what>, got <value>".
[[noreturn]] void ThrowJsonError(const std::string& file, const std::string& path,
                                 const std::string& what, const nlohmann::json& value);

/// Parses `text`; malformed JSON throws naming the file and the byte offset.
nlohmann::json ParseJsonOrThrow(const std::string& text, const std::string& file);

/// Requires `j` to be an object whose keys are all in `allowed`.
void RequireObjectWithKeys(const nlohmann::json& j, std::initializer_list<const char*> allowed,
                           const std::string& file, const std::string& path);

/// A finite number (integers accepted).
double RequireFiniteNumber(const nlohmann::json& j, const std::string& file,
                           const std::string& path);

/// How RequireNumberIn writes the bounds of its range in a message.
enum class BoundStyle {
  kSixDigits,  ///< "%.6g" (core::FormatNumber(x, 6)); an infinite upper bound reads "inf)"
  kJson,       ///< as JSON writes them: "0.0", "1000.0", "0.7853981633974483"
};

/// A finite number in [lo, hi], or (lo, hi] when `lo_open`; else throws
/// "<file>: <path>: expected a number in [lo, hi], got <value>".
double RequireNumberIn(const nlohmann::json& j, const std::string& file, const std::string& path,
                       double lo, double hi, bool lo_open = false,
                       BoundStyle style = BoundStyle::kSixDigits);

/// Appends an object key or array index to a JSON path: "a" + "b" -> "a.b", "a" + 3 -> "a[3]".
std::string JsonPath(const std::string& parent, const std::string& key);
std::string JsonPath(const std::string& parent, size_t index);

}  // namespace binpick::io
