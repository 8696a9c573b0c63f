#include "io/json_checks.h"

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "core/checks.h"
#include "core/errors.h"

namespace binpick::io {

void ThrowJsonError(const std::string& file, const std::string& path, const std::string& what,
                    const nlohmann::json& value) {
  std::string shown = value.dump();
  constexpr size_t kMaxShown = 80;
  if (shown.size() > kMaxShown) shown = shown.substr(0, kMaxShown) + "...";
  throw core::InputError(file + ": " + (path.empty() ? std::string("(root)") : path) + ": " + what +
                         ", got " + shown);
}

namespace {

std::string Bound(double x, BoundStyle style) {
  return style == BoundStyle::kJson ? nlohmann::json(x).dump() : core::FormatNumber(x, 6);
}

}  // namespace

double RequireNumberIn(const nlohmann::json& j, const std::string& file, const std::string& path,
                       double lo, double hi, bool lo_open, BoundStyle style) {
  const double value = RequireFiniteNumber(j, file, path);
  if (value > hi || value < lo || (lo_open && value == lo)) {
    const bool open_hi = style == BoundStyle::kSixDigits && std::isinf(hi);
    ThrowJsonError(file, path,
                   "expected a number in " + std::string(lo_open ? "(" : "[") + Bound(lo, style) +
                       ", " + Bound(hi, style) + (open_hi ? ")" : "]"),
                   j);
  }
  return value;
}

nlohmann::json ParseJsonOrThrow(const std::string& text, const std::string& file) {
  // nlohmann::json keeps the last of repeated keys silently; a repeated key is a mistake in
  // the file (which of the two did the author mean?), so the parser's callback rejects it,
  // naming its path. One entry per open object or array.
  struct Open {
    bool array = false;
    std::string path, key;  ///< the container's path; an object's current key
    size_t next_index = 0;  ///< an array's next element
    std::set<std::string> keys;
  };
  std::vector<Open> open;
  const auto child_path = [&open] {
    if (open.empty()) return std::string();
    Open& top = open.back();
    return top.array ? JsonPath(top.path, top.next_index++) : JsonPath(top.path, top.key);
  };
  const nlohmann::json::parser_callback_t check = [&](int, nlohmann::json::parse_event_t event,
                                                      nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start: {
        Open next;
        next.array = event == Event::array_start;
        next.path = child_path();
        open.push_back(std::move(next));
        break;
      }
      case Event::object_end:
      case Event::array_end:
        if (!open.empty()) open.pop_back();
        break;
      case Event::key: {
        Open& top = open.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second) {
          throw core::InputError(file + ": " + JsonPath(top.path, top.key) +
                                 ": duplicate key (a key may appear once in an object)");
        }
        break;
      }
      case Event::value:
        if (!open.empty() && open.back().array) ++open.back().next_index;
        break;
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, check);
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

}  // namespace binpick::io
