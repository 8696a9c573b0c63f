#include "sim/json_checks.h"

#include <cmath>

#include "core/errors.h"

namespace binpick::sim {

void ThrowJsonError(const std::string& file, const std::string& path, const std::string& what,
                    const nlohmann::json& value) {
  std::string shown = value.dump();
  constexpr size_t kMaxShown = 80;
  if (shown.size() > kMaxShown) shown = shown.substr(0, kMaxShown) + "...";
  throw core::InputError(file + ": " + (path.empty() ? std::string("(root)") : path) + ": " +
                         what + ", got " + shown);
}

nlohmann::json ParseJsonOrThrow(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw core::InputError(file + ": malformed JSON at byte " + std::to_string(e.byte) + ": " +
                           e.what());
  } catch (const nlohmann::json::exception& e) {
    // Numbers outside the double range (1e999) are rejected here rather than read as inf.
    throw core::InputError(file + ": malformed JSON: " + e.what());
  }
}

void RequireObjectWithKeys(const nlohmann::json& j, std::initializer_list<const char*> allowed,
                           const std::string& file, const std::string& path) {
  if (!j.is_object()) ThrowJsonError(file, path, "expected an object", j);
  for (const auto& item : j.items()) {
    bool known = false;
    for (const char* key : allowed) known = known || item.key() == key;
    if (!known) {
      std::string list;
      for (const char* key : allowed) list += std::string(list.empty() ? "" : ", ") + key;
      ThrowJsonError(file, JsonPath(path, item.key()), "unknown key (allowed: " + list + ")",
                     item.value());
    }
  }
}

double RequireFiniteNumber(const nlohmann::json& j, const std::string& file,
                           const std::string& path) {
  if (!j.is_number()) ThrowJsonError(file, path, "expected a finite number", j);
  const double value = j.get<double>();
  if (!std::isfinite(value)) ThrowJsonError(file, path, "expected a finite number", j);
  return value;
}

std::string JsonPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string JsonPath(const std::string& parent, size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

}  // namespace binpick::sim
