// The word fields of a deck: attachments ("Fixed", "Body2Pinned"), line ends
// ("3", "P3", "R1A") and object references in output channels. MoorDyn reads
// them by splitting the upper-cased word into alternating letter and digit
// runs; so does this, but it rejects any other character.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solver/deck/deck.hpp"

namespace vivfarm::deck {

// "Body1Pinned" -> {"BODY", "1", "PINNED"}; "12" -> {"", "12"}. The first run
// is always letters (possibly empty). nullopt if the word has any character
// other than ASCII letters and digits.
std::optional<std::vector<std::string>> word_runs(std::string_view word);

struct AttachmentWord {
  Attachment attachment = Attachment::Fixed;
  int body_id = 0;  // Body<N>, Body<N>Pinned, Turbine<N>
};

// Accepted words (case-insensitive), as MoorDyn v2 accepts them:
//   points: Fixed/Anchor/Fix, Free/Point/Connect/Con, Coupled/Vessel/Ves/Fairlead/Cpld,
//           Body<N>, Turbine<N> (a FAST.Farm turbine: Coupled, body_id = N)
//   rods:   Fixed/Anchor/Fix, Free/Point/Connect/Con, Coupled/Vessel/Ves/Cpld,
//           Pinned/Pin, Body<N>, Body<N>Pinned (Pinned, body_id = N), Turbine<N>
//   bodies: Fixed/Anchor/Fix, Free, Coupled/Vessel/Ves/Cpld, CoupledPinned/CpldPin (Pinned)
std::optional<AttachmentWord> parse_point_attachment(std::string_view word);
std::optional<AttachmentWord> parse_rod_attachment(std::string_view word);
std::optional<AttachmentWord> parse_body_attachment(std::string_view word);

extern const char* const kPointAttachmentHelp;
extern const char* const kRodAttachmentHelp;
extern const char* const kBodyAttachmentHelp;

// The canonical word the writer uses; parses back to the same attachment.
enum class Holder { Point, Rod, Body };
std::string attachment_word(Holder holder, Attachment attachment, int body_id);

// "3", "P3", "Point3", "C3", "Con3" -> point 3; "R1A", "Rod1B" -> rod end.
std::optional<LineEnd> parse_line_end(std::string_view word);
std::string line_end_word(const LineEnd& end);  // "3", "R1A", "R1B"

}  // namespace vivfarm::deck
