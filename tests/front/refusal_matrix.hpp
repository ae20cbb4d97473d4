#pragma once
// The refusal matrix (tests/front/refusals.json), read by each C++ door's test.
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

#include "grft/front/model.hpp"

namespace grft_test {

inline nlohmann::json refusal_cases() {
  std::ifstream in(std::string(GRFT_SOURCE_DIR) + "/tests/front/refusals.json");
  return nlohmann::json::parse(in).at("cases");
}

// Whether a door can express the case (no "doors": every door).
inline bool door_takes(const nlohmann::json& c, const char* door) {
  if (!c.contains("doors")) return true;
  for (const auto& d : c["doors"])
    if (d == door) return true;
  return false;
}

// The message a door must give: the option as that door spells it, then the shared words.
inline std::string expected_refusal(const nlohmann::json& c, grft::Spelling spelling) {
  const std::string opt = c.at("option");
  return (opt.empty() ? std::string() : grft::option_name(opt, spelling)) + c.at("expect").get<std::string>();
}

}  // namespace grft_test
