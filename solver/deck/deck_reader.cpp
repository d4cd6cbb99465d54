#include "solver/deck/deck_reader.hpp"

#include "base/text.hpp"
#include "base/text_file.hpp"
#include "solver/deck/internal/deck_parse.hpp"
#include "solver/deck/internal/deck_sections.hpp"

namespace vivfarm::deck {
namespace {

using Parser = Status (*)(const Section&, const std::string&, Deck&);

struct Step {
  SectionKind kind;
  Parser parse;
};

// Objects before the things that refer to them; OUTPUTS last, as it names objects.
constexpr Step kSteps[] = {
    {SectionKind::LineTypes, parse_line_types},
    {SectionKind::RodTypes, parse_rod_types},
    {SectionKind::Bodies, parse_bodies},
    {SectionKind::Points, parse_points},
    {SectionKind::Rods, parse_rods},
    {SectionKind::Lines, parse_lines},
    {SectionKind::Sliders, parse_sliders},
    {SectionKind::Options, parse_options},
};

const Section* find_section(const SectionedDeck& s, SectionKind kind) {
  for (const Section& sec : s.sections)
    if (sec.kind == kind) return &sec;
  return nullptr;
}

// MoorDyn-C v2 reads OPTIONS first, then raises the water depth to reach the
// lowest point row (z as the row gives it, whatever the attachment), so the
// depth option is optional and never leaves a point under the seabed.
void deepen_to_points(Deck& deck) {
  Options& o = deck.options;
  const double given = o.WtrDpth;
  const Point* lowest = nullptr;
  for (const Point& p : deck.points)
    if (p.pos[2] < -o.WtrDpth) {
      o.WtrDpth = -p.pos[2];
      lowest = &p;
    }
  if (lowest != nullptr && o.given.count("WtrDpth") > 0)
    deck.warnings.push_back(text::located(lowest->loc.file, lowest->loc.line,
                                          "point " + std::to_string(lowest->id) + " lies below WtrDpth " +
                                              text::format_real(given) + "; the water depth is raised to " +
                                              text::format_real(o.WtrDpth) + " m, as MoorDyn does"));
}

// Coupled objects are moved by a host program (OpenFAST, a driver); vivfarm has
// none, so they stay where the deck puts them, as fixed ones, which is what
// MoorDyn does when its caller passes the deck's positions at rest.
void note_coupled(Deck& deck) {
  auto note = [&](const SourceLoc& loc, const std::string& what) {
    deck.warnings.push_back(
        text::located(loc.file, loc.line,
                      what + " is coupled (moved by a host program, which vivfarm does not have): it is held "
                             "where the deck puts it, as a fixed one"));
  };
  for (const Body& b : deck.bodies)
    if (b.attachment == Attachment::Coupled) note(b.loc, "body " + std::to_string(b.id));
  for (const Rod& r : deck.rods)
    if (r.attachment == Attachment::Coupled) note(r.loc, "rod " + std::to_string(r.id));
  for (const Point& p : deck.points)
    if (p.attachment == Attachment::Coupled) note(p.loc, "point " + std::to_string(p.id));
}

}  // namespace

Expected<Deck> read_deck_text(std::string_view text, const std::string& name) {
  const std::vector<text::NumberedLine> lines = text::split_lines(text);
  Expected<SectionedDeck> sectioned = split_sections(lines, name);
  if (!sectioned) return sectioned.error();

  Deck deck;
  deck.title = sectioned->title;
  for (const Step& step : kSteps) {
    if (const Section* sec = find_section(*sectioned, step.kind))
      if (Status s = step.parse(*sec, name, deck); !s) return s.error();
  }
  const Section* lines_sec = find_section(*sectioned, SectionKind::Lines);
  if (deck.lines.empty())
    return text::expected_error(name, lines_sec ? lines_sec->line : 0,
                                "a LINES section with at least one line", "none");
  if (Status s = check_references(deck); !s) return s.error();
  const Section* options_sec = find_section(*sectioned, SectionKind::Options);
  deck.options.section_at = SourceLoc{name, options_sec ? options_sec->line : 0};
  if (Status s = check_time_step(deck); !s) return s.error();
  deepen_to_points(deck);
  note_coupled(deck);
  if (const Section* out = find_section(*sectioned, SectionKind::Outputs))
    if (Status s = parse_outputs(*out, name, deck); !s) return s.error();
  return deck;
}

Expected<Deck> read_deck_file(const std::filesystem::path& path) {
  Expected<std::string> text = read_text_file(path, "MoorDyn deck");
  if (!text) return text.error();
  Expected<Deck> deck = read_deck_text(*text, path.string());
  if (deck) deck->path = path;
  return deck;
}

}  // namespace vivfarm::deck
