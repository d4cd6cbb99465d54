// The JSON texts a study database stores for a case (spec/farm.md, "A study"):
// design values as an object, overrides as an ordered array of [path, value]
// (the settings' codec is settings_codec.hpp). Numbers are written
// in shortest round-trip form, so a value read back is the same double.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "study/case_overrides.hpp"

namespace vivfarm::study {

// {"EA1": 1e6, "M1": 4.2}
std::string design_to_json(const std::map<std::string, double>& design);
Expected<std::map<std::string, double>> design_from_json(std::string_view text);

// [["point.3.mass", 4.2], ["line_type.bungee1.EA", 1e6]]
std::string overrides_to_json(const std::vector<Override>& overrides);
Expected<std::vector<Override>> overrides_from_json(std::string_view text);

}  // namespace vivfarm::study
