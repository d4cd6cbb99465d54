#include "solver/deck/internal/deck_words.hpp"

#include <cctype>
#include <initializer_list>

#include "base/text.hpp"

namespace vivfarm::deck {
namespace {

bool one_of(const std::string& s, std::initializer_list<std::string_view> options) {
  for (std::string_view o : options)
    if (s == o) return true;
  return false;
}

std::optional<int> positive(const std::string& digits) {
  const std::optional<int> n = text::parse_int(digits);
  if (!n || *n < 1) return std::nullopt;
  return n;
}

const std::initializer_list<std::string_view> kFixed = {"FIXED", "ANCHOR", "FIX"};
const std::initializer_list<std::string_view> kFree = {"FREE", "POINT", "CONNECT", "CON"};
const std::initializer_list<std::string_view> kCoupled = {"COUPLED", "VESSEL", "VES", "CPLD"};
const std::initializer_list<std::string_view> kPinned = {"PINNED", "PIN"};

// Words without a number: one run of letters.
std::optional<Attachment> plain_word(const std::vector<std::string>& runs, bool fairlead_ok) {
  if (runs.size() != 1) return std::nullopt;
  const std::string& w = runs[0];
  if (one_of(w, kFixed)) return Attachment::Fixed;
  if (one_of(w, kFree)) return Attachment::Free;
  if (one_of(w, kCoupled) || (fairlead_ok && w == "FAIRLEAD")) return Attachment::Coupled;
  return std::nullopt;
}

}  // namespace

const char* const kPointAttachmentHelp =
    "a point attachment (Fixed/Anchor, Free/Point/Connect, Coupled/Vessel/Fairlead, Body<N> "
    "or Turbine<N>)";
const char* const kRodAttachmentHelp =
    "a rod attachment (Fixed/Anchor, Free/Point/Connect, Coupled/Vessel, Pinned, Body<N>, "
    "Body<N>Pinned or Turbine<N>)";
const char* const kBodyAttachmentHelp =
    "a body attachment (Fixed/Anchor, Free, Coupled/Vessel or CoupledPinned)";

std::optional<std::vector<std::string>> word_runs(std::string_view word) {
  std::vector<std::string> runs(1);
  bool in_digits = false;
  for (char c : word) {
    const unsigned char u = static_cast<unsigned char>(c);
    const bool digit = std::isdigit(u) != 0;
    if (!digit && std::isalpha(u) == 0) return std::nullopt;
    if (digit != in_digits) {
      runs.emplace_back();
      in_digits = digit;
    }
    runs.back() += static_cast<char>(std::toupper(u));
  }
  return runs;
}

std::optional<AttachmentWord> parse_point_attachment(std::string_view word) {
  const auto runs = word_runs(word);
  if (!runs) return std::nullopt;
  if (const auto a = plain_word(*runs, true)) return AttachmentWord{*a, 0};
  if (runs->size() == 2 && ((*runs)[0] == "BODY" || (*runs)[0] == "TURBINE")) {
    const auto n = positive((*runs)[1]);
    if (!n) return std::nullopt;
    return AttachmentWord{(*runs)[0] == "BODY" ? Attachment::Body : Attachment::Coupled, *n};
  }
  return std::nullopt;
}

std::optional<AttachmentWord> parse_rod_attachment(std::string_view word) {
  const auto runs = word_runs(word);
  if (!runs) return std::nullopt;
  if (const auto a = plain_word(*runs, false)) return AttachmentWord{*a, 0};
  if (runs->size() == 1 && one_of((*runs)[0], kPinned)) return AttachmentWord{Attachment::Pinned, 0};
  if ((runs->size() == 2 || runs->size() == 3) && ((*runs)[0] == "BODY" || (*runs)[0] == "TURBINE")) {
    const auto n = positive((*runs)[1]);
    if (!n) return std::nullopt;
    if ((*runs)[0] == "TURBINE")
      return runs->size() == 2 ? std::optional(AttachmentWord{Attachment::Coupled, *n}) : std::nullopt;
    if (runs->size() == 2) return AttachmentWord{Attachment::Body, *n};
    if (one_of((*runs)[2], kPinned)) return AttachmentWord{Attachment::Pinned, *n};
  }
  return std::nullopt;
}

std::optional<AttachmentWord> parse_body_attachment(std::string_view word) {
  const auto runs = word_runs(word);
  if (!runs || runs->size() != 1) return std::nullopt;
  const std::string& w = (*runs)[0];
  if (one_of(w, kFixed)) return AttachmentWord{Attachment::Fixed, 0};
  if (w == "FREE") return AttachmentWord{Attachment::Free, 0};
  if (one_of(w, kCoupled)) return AttachmentWord{Attachment::Coupled, 0};
  if (w == "COUPLEDPINNED" || w == "CPLDPIN") return AttachmentWord{Attachment::Pinned, 0};
  return std::nullopt;
}

std::string attachment_word(Holder holder, Attachment attachment, int body_id) {
  switch (attachment) {
    case Attachment::Fixed:
      return "Fixed";
    case Attachment::Free:
      return "Free";
    case Attachment::Coupled:
      return body_id > 0 && holder != Holder::Body ? "Turbine" + std::to_string(body_id) : "Coupled";
    case Attachment::Pinned:
      if (holder == Holder::Body) return "CoupledPinned";
      return body_id > 0 ? "Body" + std::to_string(body_id) + "Pinned" : "Pinned";
    case Attachment::Body:
      return "Body" + std::to_string(body_id);
  }
  return "";
}

std::optional<LineEnd> parse_line_end(std::string_view word) {
  const auto runs = word_runs(word);
  if (!runs || runs->size() < 2) return std::nullopt;
  const std::string& kind = (*runs)[0];
  const auto n = positive((*runs)[1]);
  if (!n) return std::nullopt;
  if (runs->size() == 2 && one_of(kind, {"", "P", "POINT", "C", "CON"}))
    return LineEnd{LineEnd::Kind::Point, *n};
  if (runs->size() == 3 && (kind == "R" || kind == "ROD")) {
    if ((*runs)[2] == "A") return LineEnd{LineEnd::Kind::RodA, *n};
    if ((*runs)[2] == "B") return LineEnd{LineEnd::Kind::RodB, *n};
  }
  return std::nullopt;
}

std::string line_end_word(const LineEnd& end) {
  switch (end.kind) {
    case LineEnd::Kind::Point:
      return std::to_string(end.id);
    case LineEnd::Kind::RodA:
      return std::string("R").append(std::to_string(end.id)).append("A");
    case LineEnd::Kind::RodB:
      return std::string("R").append(std::to_string(end.id)).append("B");
  }
  return "";
}

}  // namespace vivfarm::deck
