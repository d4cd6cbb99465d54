#include "study/scenarios.hpp"

#include "base/text.hpp"
#include "study/unit_random.hpp"

namespace vivfarm::study {
namespace {

// SplitMix64's finaliser: distinct inputs give well-mixed, distinct engine seeds.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// One draw of a perturbation kind for one scenario, from a stream of its own.
double draw(const Perturbation& p, std::uint64_t seed, std::int64_t index, std::uint64_t kind) {
  if (!p.on) return 0.0;
  UnitRandom random(mix(mix(seed ^ kind) + static_cast<std::uint64_t>(index)));
  return p.distribution == Distribution::normal ? p.spread * random.normal()
                                                : p.spread * (2.0 * random.unit() - 1.0);
}

}  // namespace

std::uint64_t scenario_seed(const ScenarioSpec& spec, std::uint64_t study_seed) {
  return spec.seed ? *spec.seed : mix(study_seed ^ 0x5CE7A1205CE7A120ULL);
}

CurrentPerturbation draw_perturbation(const ScenarioSpec& spec, std::uint64_t seed, std::int64_t index) {
  CurrentPerturbation p;
  p.scale = 1.0 + draw(spec.scale, seed, index, 1);
  p.time_shift = draw(spec.time_shift, seed, index, 2);
  p.shear = draw(spec.shear, seed, index, 3);
  return p;
}

Expected<std::vector<Scenario>> make_scenarios(const ScenarioSpec& spec, std::uint64_t seed,
                                               const std::vector<ScenarioSource>& sources, int kind,
                                               std::int64_t count) {
  std::vector<Scenario> out;
  const auto j_count = static_cast<std::int64_t>(sources.size());
  for (std::int64_t k = 0; k < count; ++k) {
    Scenario s;
    s.index = k;
    s.source = static_cast<int>(k % j_count);
    const ScenarioSource& source = sources[static_cast<std::size_t>(s.source)];
    s.source_name = source.name;
    s.weight = source.weight;
    s.perturbation = draw_perturbation(spec, seed, k);
    const std::string note = "vivfarm scenario " + std::to_string(k) + ": scale " +
                             text::format_real(s.perturbation.scale) + ", time shift " +
                             text::format_real(s.perturbation.time_shift) + " s, shear " +
                             text::format_real(s.perturbation.shear);
    auto text = perturbed_current(source.text, kind, source.name, s.perturbation, note);
    if (!text) return text.error();
    s.current_text = std::move(*text);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace vivfarm::study
