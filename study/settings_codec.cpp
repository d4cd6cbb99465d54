#include "study/settings_codec.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace vivfarm::study {
namespace {

using nlohmann::json;

bool finite_number(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

bool finite_numbers(const json& v, const char* key, std::size_t min_size, std::size_t max_size) {
  return v.contains(key) && v[key].is_array() && v[key].size() >= min_size && v[key].size() <= max_size &&
         std::all_of(v[key].begin(), v[key].end(), finite_number);
}

}  // namespace

std::string settings_to_json(const StudySettings& s) {
  json out = json::object();
  out["t_end"] = s.t_end;
  out["dt"] = s.dt ? json(*s.dt) : json(nullptr);
  out["scheme"] = s.scheme;
  out["sensor_z"] = s.sensor_z;
  out["window"] = json::array({s.window[0], s.window[1]});
  return out.dump();
}

Expected<StudySettings> settings_from_json(std::string_view text) {
  const json v = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (v.is_discarded()) return Error{"settings: not valid JSON"};
  if (!v.is_object() || !v.contains("t_end") || !finite_number(v["t_end"]) || !v.contains("scheme") ||
      !v["scheme"].is_string() || !finite_numbers(v, "sensor_z", 1, SIZE_MAX) ||
      !finite_numbers(v, "window", 2, 2) ||
      (v.contains("dt") && !v["dt"].is_null() && !finite_number(v["dt"]))) {
    return Error{"settings: expected {t_end, dt|null, scheme, sensor_z[one or more], window[2]}"};
  }
  StudySettings s;
  s.t_end = v["t_end"].get<double>();
  if (v.contains("dt") && !v["dt"].is_null()) s.dt = v["dt"].get<double>();
  s.scheme = v["scheme"].get<std::string>();
  s.sensor_z = v["sensor_z"].get<std::vector<double>>();
  for (std::size_t i = 0; i < 2; ++i) s.window[i] = v["window"][i].get<double>();
  return s;
}

run::RunSettings run_settings(const StudySettings& settings) {
  run::RunSettings run;
  run.t_end = settings.t_end;
  run.dt = settings.dt;
  run.scheme = settings.scheme;
  run.sensor_z = settings.sensor_z;
  run.window_a = settings.window[0];
  run.window_b = settings.window[1];
  return run;
}

}  // namespace vivfarm::study
