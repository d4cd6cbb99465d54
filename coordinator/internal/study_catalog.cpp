#include "coordinator/internal/study_catalog.hpp"

#include "proto/content_hash.hpp"
#include "study/robust_plan.hpp"
#include "study/settings_codec.hpp"

namespace vivfarm::coordinator {

std::string study_key_of(const study::StudyDefinition& d) {
  std::string all;
  const std::string settings = study::settings_to_json(d.settings);
  for (const std::string* part :
       {&d.spec_text, &d.deck_text, &d.baseline_deck_text, &d.current_text, &settings}) {
    all += *part;
    all += '\0';
  }
  all += std::to_string(d.seed) + '\0' + std::to_string(d.current_kind);
  if (d.robust) {
    all += '\0' + study::robust_plan_to_json(*d.robust);
    for (const study::Scenario& s : d.robust->scenarios) all += '\0' + proto::content_hash(s.current_text);
  }
  return proto::content_hash(all);
}

StudyCatalog StudyCatalog::build(const study::StudyDefinition& definition,
                                 const std::vector<storage::CaseRecord>& cases, double wall_limit_s) {
  StudyCatalog catalog;
  catalog.study_key_ = study_key_of(definition);
  catalog.wall_limit_s_ = wall_limit_s;
  catalog.current_kind_ = definition.current_text.empty() ? 0 : definition.current_kind;
  for (const std::string* text :
       {&definition.deck_text, &definition.baseline_deck_text, &definition.current_text}) {
    if (!text->empty()) catalog.texts_[proto::content_hash(*text)] = *text;
  }
  catalog.design_deck_hash_ = proto::content_hash(definition.deck_text);
  catalog.baseline_deck_hash_ = proto::content_hash(definition.baseline_deck_text);
  catalog.current_hash_ = proto::content_hash(definition.current_text);

  if (definition.robust) {
    for (const study::Scenario& s : definition.robust->scenarios) {
      catalog.scenario_hashes_.push_back(proto::content_hash(s.current_text));
      catalog.texts_[catalog.scenario_hashes_.back()] = s.current_text;
    }
  }
  catalog.settings_json_ = study::settings_to_json(definition.settings);
  catalog.sensors_ = definition.settings.sensor_z.size();
  for (const storage::CaseRecord& record : cases) catalog.add_case(record.definition);
  return catalog;
}

std::uint32_t StudyCatalog::index_of(std::vector<std::string> item,
                                     std::vector<std::vector<std::string>>& table) {
  // A study has a few distinct lists (the designs', the baseline's, a scenario's current),
  // so a linear search costs nothing beside the case it is for.
  for (std::size_t k = table.size(); k-- > 0;)
    if (table[k] == item) return static_cast<std::uint32_t>(k);
  table.push_back(std::move(item));
  return static_cast<std::uint32_t>(table.size() - 1);
}

void StudyCatalog::add_case(const study::CaseDef& c) {
  const bool scenario = c.scenario && static_cast<std::size_t>(*c.scenario) < scenario_hashes_.size();
  CaseEntry entry;
  entry.baseline = c.is_baseline();
  std::vector<std::string> paths;
  paths.reserve(c.overrides.size());
  entry.values.reserve(c.overrides.size());
  for (const auto& [path, value] : c.overrides) {
    paths.push_back(path);
    entry.values.push_back(value);
  }
  entry.paths = index_of(std::move(paths), override_paths_);
  entry.current = index_of(
      {scenario ? scenario_hashes_[static_cast<std::size_t>(*c.scenario)] : current_hash_}, current_hashes_);
  cases_[c.id] = std::move(entry);
}

bool StudyCatalog::is_baseline(std::int64_t case_id) const {
  auto it = cases_.find(case_id);
  return it != cases_.end() && it->second.baseline;
}

const std::string* StudyCatalog::text(const std::string& hash) const {
  auto it = texts_.find(hash);
  return it == texts_.end() ? nullptr : &it->second;
}

wire::CaseAssignment StudyCatalog::assignment(std::int64_t case_id, int attempt) const {
  const CaseEntry& entry = cases_.at(case_id);
  wire::CaseAssignment a;
  a.set_study_key(study_key_);
  a.set_case_id(case_id);
  a.set_attempt(static_cast<std::uint32_t>(attempt));
  a.set_deck_hash(entry.baseline ? baseline_deck_hash_ : design_deck_hash_);
  a.set_current_hash(current_hashes_[entry.current].front());
  a.set_current_kind(current_kind_);
  const std::vector<std::string>& paths = override_paths_[entry.paths];
  for (std::size_t k = 0; k < paths.size(); ++k) {
    wire::Override* o = a.add_overrides();
    o->set_path(paths[k]);
    o->set_value(entry.values[k]);
  }
  a.set_settings_json(settings_json_);
  a.set_wall_limit_s(wall_limit_s_);
  return a;
}

}  // namespace vivfarm::coordinator
