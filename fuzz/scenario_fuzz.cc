// Fuzzes scenario loading and validation (the text LoadScenario reads, through
// ParseJsonOrThrow and ParseScenario): any text is either a scenario or a
// core::InputError, never a crash, a hang or another exception; an accepted scenario
// survives the round trip through ScenarioToJson unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/errors.h"
#include "io/json_checks.h"
#include "sim/scene/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  binpick::sim::Scenario scenario;
  try {
    scenario = binpick::sim::ParseScenario(binpick::io::ParseJsonOrThrow(text, "fuzz.json"),
                                           "/nonexistent/fuzz.json");
  } catch (const binpick::core::InputError&) {
    return 0;
  }
  // What a run records must load again, to the same scenario.
  const nlohmann::json recorded = binpick::sim::ScenarioToJson(scenario);
  const binpick::sim::Scenario again =
      binpick::sim::ParseScenario(recorded, "/nonexistent/fuzz.json");
  if (binpick::sim::ScenarioToJson(again) != recorded) std::abort();
  return 0;
}
