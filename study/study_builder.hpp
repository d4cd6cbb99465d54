// From a spec to a study: the stored definition and every case with the deck
// overrides it implies (docs/study-spec.md).
//
// Each design case's overrides are, in this order: the [[fixed]] fields, the
// [[variable]] values, the [[derived]] fields (spec order within each), then,
// with mass_matching, the mass_per_length of every cable line type and rod
// type (mass_budget.hpp). The baseline (case 0) runs the stored baseline deck,
// which already has the fixed fields, with no overrides.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "study/bnes_layout.hpp"
#include "study/case_stream.hpp"
#include "study/mass_budget.hpp"
#include "study/study_definition.hpp"
#include "study/study_spec.hpp"

namespace vivfarm::study {

// Reads the deck and the current file the spec names (paths relative to
// `spec_dir`; the current defaults to MoorDyn's file name beside the deck),
// checks every target against the deck and derives the baseline deck text.
// `notes`, if given, receives what a run of the study deck and of the baseline deck
// would warn of its start (run::sensor_problems), prefixed with which deck.
Expected<StudyDefinition> define_study(const StudySpec& spec, const std::filesystem::path& spec_dir,
                                       std::uint64_t seed, std::vector<std::string>* notes = nullptr);

// The baseline (id 0) then designs 1..n_designs, sampled with `definition.seed`, whole
// (a plain study's cases; CaseStream gives them a piece at a time).
Expected<std::vector<CaseDef>> build_ensemble(const StudySpec& spec, const StudyDefinition& definition);

// What create_study found, for the user's summary.
struct StudyFacts {
  BnesLayout bnes;                         // in the study deck
  MassBudget deck_mass;                    // the study deck with the fixed fields, before mass matching
  MassBudget baseline_mass;                // the baseline deck
  bool seed_drawn = false;                 // the spec gave no seed; one was drawn
  bool mass_matching = false;              // the spec's mass_matching: every design weighs the baseline
  std::vector<std::string> deck_warnings;  // the study deck's (the reader's), then its runs' start notes
};

struct Study {
  StudyDefinition definition;
  std::vector<CaseDef> cases;  // baseline first
  StudyFacts facts;
};

// A study ready to be stored: its definition, the facts, and its cases still to be built a
// piece at a time (docs/storage.md, "Creating a large study").
struct StudyPlan {
  StudyDefinition definition;
  StudyFacts facts;
  CaseStream cases;
};

// Reads the spec file and plans the study; create_study below is the same study, its cases
// built whole. Without a seed in the spec, one is drawn as create_study draws it.
Expected<StudyPlan> plan_study(const std::filesystem::path& spec_file,
                               std::optional<std::uint64_t> seed_if_unset = std::nullopt);

// Reads the spec file and builds the whole study. Without a seed in the spec,
// one is drawn from std::random_device (63 bits, so it can be written back
// into a spec) and stored in the definition.
// `seed_if_unset`, if given, is used instead of drawing one (to rebuild a stored study).
// The deck and current files a spec names, resolved as create_study resolves them (none
// when the spec cannot be read; the deck alone when its Currents cannot be read): the files
// an output must not overwrite.
std::vector<std::filesystem::path> spec_input_files(const std::filesystem::path& spec_file);

Expected<Study> create_study(const std::filesystem::path& spec_file,
                             std::optional<std::uint64_t> seed_if_unset = std::nullopt);

// The files the spec names (its deck, and the current file it or the deck implies) that do
// not exist; empty when all do, or when the spec itself cannot be read.
std::vector<std::filesystem::path> missing_inputs(const std::filesystem::path& spec_file);

// Of the files the spec names, those that exist and no longer hold the stored texts (the
// study deck, and the current file of kind `current_kind`).
std::vector<std::filesystem::path> changed_inputs(const std::filesystem::path& spec_file,
                                                  const std::string& deck_text,
                                                  const std::string& current_text, int current_kind);

}  // namespace vivfarm::study
