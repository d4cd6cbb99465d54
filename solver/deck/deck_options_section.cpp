// The OPTIONS section: rows `value keyword [description...]`.
#include "solver/deck/internal/deck_options.hpp"
#include "solver/deck/internal/deck_parse.hpp"

namespace vivfarm::deck {
namespace {

// Options whose MoorDyn meaning vivfarm cannot honour, so the deck is refused.
Status refuse_unsupported(const Row& row) {
  const std::string& keyword = row[1];
  if (text::iequals(keyword, "WaveKin")) {
    const auto v = text::parse_real(row[0]);
    if (!v || *v != 0) return row.expected("WaveKin 0 (vivfarm simulates currents only, no waves)", row[0]);
  }
  if (text::iequals(keyword, "SeafloorFile") || text::iequals(keyword, "WaterKin"))
    return row.expected("a flat seabed and MoorDyn-C currents (option " + keyword + " is not supported)",
                        row.text());
  return ok_status();
}

Status read_option(const Row& row, Deck& deck) {
  Options& o = deck.options;
  const std::string& value = row[0];
  const std::string& keyword = row[1];
  if (Status s = refuse_unsupported(row); !s) return s;
  const OptionSpec* spec = find_option(keyword);
  if (spec == nullptr) {
    if (text::iequals(keyword, "WaveKin")) return ok_status();  // 0: no waves, as here
    o.unknown[keyword] = row.loc();
    const std::string_view reason = ignored_option_reason(keyword);
    deck.warnings.push_back(text::located(
        row.loc().file, row.number(),
        reason.empty()
            ? "unknown option keyword '" + keyword + "'; ignored"
            : "option '" + keyword + "' is not used by vivfarm (" + std::string(reason) + "); ignored"));
    return ok_status();
  }
  const std::string name(spec->name);
  if (const auto it = o.given.find(name); it != o.given.end())
    deck.warnings.push_back(text::located(row.loc().file, row.number(),
                                          "option " + name +
                                              " is given more than once; "
                                              "this later value is used, as in MoorDyn"));
  if (spec->kind == OptionSpec::Kind::Text) {
    o.*spec->text = value;
  } else {
    const std::string what = "option " + name + " (" + std::string(spec->meaning) + ")";
    const auto number = text::parse_real(value);
    if (!number) return row.expected(what + " as a number", value);
    const std::string problem = option_value_problem(*spec, *number);
    if (!problem.empty()) return row.expected(what + " to be " + problem, value);
    if (spec->kind == OptionSpec::Kind::Real)
      o.*spec->real = *number;
    else
      o.*spec->integer = static_cast<int>(*number);
  }
  o.given[name] = value;
  o.given_at[name] = row.loc();
  return ok_status();
}

}  // namespace

Status parse_options(const Section& s, const std::string& file, Deck& deck) {
  for (const Row& row : data_rows(s, file)) {
    if (row.size() < 2) return row.expected("an option row 'value keyword'", row.text());
    if (Status st = read_option(row, deck); !st) return st;
  }
  return ok_status();
}

}  // namespace vivfarm::deck
