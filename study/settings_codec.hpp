// A study's run settings (StudySettings) in every form they take: the JSON text the
// study database stores and the wire carries, and the solver's RunSettings a case runs
// with. The one place these are converted, so that what is stored is what runs.
#pragma once

#include <string>
#include <string_view>

#include "base/expected.hpp"
#include "solver/run/simulate.hpp"
#include "study/study_spec.hpp"

namespace vivfarm::study {

// {"t_end": 10, "dt": null, "scheme": "auto", "sensor_z": [-5, -10, -19], "window": [0, 10]}
// Numbers in shortest round-trip form: a value read back is the same double.
std::string settings_to_json(const StudySettings& settings);
// One or more sensors; every number finite.
Expected<StudySettings> settings_from_json(std::string_view text);

// The solver's settings for every case of a study.
run::RunSettings run_settings(const StudySettings& settings);

}  // namespace vivfarm::study
