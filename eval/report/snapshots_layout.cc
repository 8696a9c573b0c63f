#include "eval/report/snapshots_layout.h"

#include <cstdio>

namespace binpick::eval {

std::string SnapshotTrialFolder(std::int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "trial_%06lld", static_cast<long long>(index));
  return buf;
}

std::string SnapshotFileStem(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_';
    if (!ok) c = '_';
  }
  return out.empty() ? "_" : out;
}

}  // namespace binpick::eval
