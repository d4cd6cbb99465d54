#include "study/case_json.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace vivfarm::study {
namespace {

using nlohmann::json;

Expected<json> parse(std::string_view text, const char* what) {
  json value = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) return Error{std::string(what) + ": not valid JSON"};
  return value;
}

bool finite_number(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

}  // namespace

std::string design_to_json(const std::map<std::string, double>& design) {
  json out = json::object();
  for (const auto& [name, value] : design) out[name] = value;
  return out.dump();
}

Expected<std::map<std::string, double>> design_from_json(std::string_view text) {
  auto value = parse(text, "design values");
  if (!value) return value.error();
  if (!value->is_object()) return Error{"design values: expected a JSON object"};
  std::map<std::string, double> design;
  for (const auto& [name, v] : value->items()) {
    if (!finite_number(v)) return Error{"design values: '" + name + "' is not a finite number"};
    design[name] = v.get<double>();
  }
  return design;
}

std::string overrides_to_json(const std::vector<Override>& overrides) {
  json out = json::array();
  for (const auto& [path, value] : overrides) out.push_back(json::array({path, value}));
  return out.dump();
}

Expected<std::vector<Override>> overrides_from_json(std::string_view text) {
  auto value = parse(text, "overrides");
  if (!value) return value.error();
  if (!value->is_array()) return Error{"overrides: expected a JSON array of [path, value]"};
  std::vector<Override> overrides;
  for (std::size_t i = 0; i < value->size(); ++i) {
    const json& pair = (*value)[i];
    if (!pair.is_array() || pair.size() != 2 || !pair[0].is_string() || !finite_number(pair[1])) {
      return Error{"overrides: entry " + std::to_string(i) + " is not [path, finite number]"};
    }
    overrides.emplace_back(pair[0].get<std::string>(), pair[1].get<double>());
  }
  return overrides;
}

}  // namespace vivfarm::study
