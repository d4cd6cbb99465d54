// A study spec as the user wrote it (docs/study-spec.md): which deck and current,
// how to simulate and measure, and the design space. Plain data; spec_reader
// fills it from TOML, study_builder turns it into a StudyDefinition and cases.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vivfarm::study {

// Where a spec entry came from, for messages ("p1.toml:42").
struct SpecLoc {
  std::string file;
  int line = 0;               // 1-based; 0 when unknown
  std::string where() const;  // "file:line" or "file"
};

enum class Scale { Linear, Log10 };  // log10: the exponent is sampled uniformly

// A sampled design variable: value in [min, max] written to one deck field.
struct DesignVariable {
  std::string name;    // identifier usable in derived expressions
  std::string target;  // deck override path, e.g. "point.3.mass" (deck/deck_override.hpp)
  double min = 0;      // in the target field's SI unit
  double max = 0;      // in the target field's SI unit; > min
  Scale scale = Scale::Linear;
  std::string group;  // "" or a group name; a tiled group shares a smaller LHS
  SpecLoc loc;
};

// A deck field computed from the design variables of each case.
struct DerivedField {
  std::string target;  // deck override path
  std::string expr;    // muparser expression over variable names, e.g. "max(EA1/1e6, 300)"
  SpecLoc loc;
};

// A deck field set to the same value in every design case.
struct FixedField {
  std::string target;  // deck override path
  double value = 0;    // in the target field's SI unit
  SpecLoc loc;
};

// How each case is simulated and measured (docs/model-equations.md section 6).
struct StudySettings {
  double t_end = 10.0;                               // s, simulated time
  std::optional<double> dt;                          // s; unset: the scheme chooses
  std::string scheme = "auto";                       // solver scheme name
  std::vector<double> sensor_z{-5.0, -10.0, -19.0};  // m, P2P sensing depths at t = 0, one or more
  std::array<double, 2> window{0.0, 10.0};           // s, P2P window [t_a, t_b]
};

// The [scenarios] section (docs/study-spec.md, "Scenarios"): the currents every design is
// judged under, how a design's runs make its objectives, and the race that spends runs
// where the answer is still open.
enum class Distribution { normal, uniform };  // normal: spread is the SD; uniform: +- spread

// One seeded perturbation of the study's current, drawn for each scenario.
struct Perturbation {
  bool on = false;
  Distribution distribution = Distribution::normal;
  double spread = 0;  // scale and shear: a fraction; time_shift: s
  SpecLoc loc;
};

// A current file the designs also run under, with its weight among the currents.
struct ExtraCurrent {
  std::string file;  // path as written, relative to the spec's folder
  double weight = 1.0;
  SpecLoc loc;
};

// The race (results/race_policy.hpp); without it every design runs `count` scenarios.
struct RaceSpec {
  std::int64_t min_scenarios = 4;
  std::int64_t max_scenarios = 32;
  double confidence = 0.95;
  double tolerance = 0.01;  // relative, of the best norm
  std::int64_t budget = 0;  // cases in all, 0: no limit
  bool keep_front = false;  // also keep designs that may be on the front
  SpecLoc loc;
};

struct ScenarioSpec {
  std::int64_t count = 0;              // without a race: scenarios every design runs
  std::optional<std::uint64_t> seed;   // unset: the study's seed
  double current_weight = 1.0;         // the study's own current's weight
  Perturbation scale;                  // u -> (1 + e) u, the whole field
  Perturbation time_shift;             // u(z, t) -> u(z, t - tau): the same current, tau s later
  Perturbation shear;                  // u -> (1 + s (z - z_mid) / (z_top - z_bottom)) u
  std::vector<ExtraCurrent> currents;  // more currents, each a scenario of every block
  std::string aggregate = "mean";      // mean | worst | cvar
  double cvar_level = 0.9;             // cvar: the mean of the worst 1 - level
  std::optional<RaceSpec> race;
  SpecLoc loc;
};

struct StudySpec {
  std::string name;                   // study name, for messages and exports
  std::optional<std::uint64_t> seed;  // unset: create_study draws one and stores it
  std::string deck;                   // path as written, relative to the spec's folder
  std::string current;                // path as written; "" = beside the deck, MoorDyn's name
  std::optional<int> current_kind;    // 1 | 2; unset: the deck's Currents option
  StudySettings settings;
  int n_designs = 0;                      // design cases (the baseline comes on top)
  std::map<std::string, int> tiles;       // group -> distinct tuples sampled (the paper's mass triplets)
  std::vector<DesignVariable> variables;  // spec order = sampling order
  std::vector<DerivedField> derived;      // spec order = override order
  std::vector<FixedField> fixed;          // spec order = override order
  bool mass_matching = false;             // docs/model-equations.md section 5
  std::optional<std::vector<int>> bnes_points;  // unset: detect BNES masses in the deck
  std::optional<ScenarioSpec> scenarios;        // unset: one run per design, the study's current
  std::string source;                           // spec file name, for messages
  std::string text;                             // spec text as given
  // Where keys checked after parsing are written, for messages.
  SpecLoc deck_loc, bnes_loc;
  SpecLoc current_loc;  // `current`, else `current_kind`, else `deck` (where the current comes from)
  SpecLoc sensors_loc;  // [metrics] sensors_z, or the [metrics] table, or none
  std::map<std::string, SpecLoc> tile_locs;  // [sampling.tiles] group -> its line
};

}  // namespace vivfarm::study
