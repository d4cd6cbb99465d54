#include "coordinator/internal/study_catalog.hpp"

#include "proto/content_hash.hpp"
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

  catalog.settings_json_ = study::settings_to_json(definition.settings);
  catalog.sensors_ = definition.settings.sensor_z.size();
  for (const storage::CaseRecord& record : cases) {
    const study::CaseDef& c = record.definition;
    catalog.cases_[c.id] = CaseEntry{c.is_baseline(), c.overrides};
  }
  return catalog;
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
  a.set_current_hash(current_hash_);
  a.set_current_kind(current_kind_);
  for (const auto& [path, value] : entry.overrides) {
    wire::Override* o = a.add_overrides();
    o->set_path(path);
    o->set_value(value);
  }
  a.set_settings_json(settings_json_);
  a.set_wall_limit_s(wall_limit_s_);
  return a;
}

}  // namespace vivfarm::coordinator
