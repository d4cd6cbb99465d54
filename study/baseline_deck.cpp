#include "study/baseline_deck.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <string>

namespace vivfarm::study {
namespace {

using IdMap = std::map<int, int>;  // old id -> new id; absent: removed

// OUTPUTS channels that carry an object number: the prefix, and which map renumbers it.
enum class Numbered { Line, Point };
struct ChannelPrefix {
  const char* text;
  Numbered kind;
};
constexpr ChannelPrefix kPrefixes[] = {
    {"FAIRTEN", Numbered::Line}, {"ANCHTEN", Numbered::Line}, {"LINE", Numbered::Line},
    {"POINT", Numbered::Point},  {"CON", Numbered::Point},
};

bool starts_with_nocase(const std::string& s, const char* prefix) {
  std::size_t n = std::char_traits<char>::length(prefix);
  if (s.size() < n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::toupper(static_cast<unsigned char>(s[i])) != prefix[i]) return false;
  }
  return true;
}

// The channel with its object number renumbered; nullopt when the object is gone.
std::optional<std::string> remap_channel(const std::string& channel, const IdMap& lines,
                                         const IdMap& points) {
  for (const ChannelPrefix& prefix : kPrefixes) {
    if (!starts_with_nocase(channel, prefix.text)) continue;
    std::size_t start = std::char_traits<char>::length(prefix.text);
    std::size_t end = start;
    while (end < channel.size() && std::isdigit(static_cast<unsigned char>(channel[end]))) ++end;
    if (end == start) return channel;  // no number: not an object channel
    int id = std::stoi(channel.substr(start, end - start));
    const IdMap& map = prefix.kind == Numbered::Line ? lines : points;
    auto it = map.find(id);
    if (it == map.end()) return std::nullopt;
    return channel.substr(0, start) + std::to_string(it->second) + channel.substr(end);
  }
  return channel;
}

}  // namespace

deck::Deck make_baseline_deck(const deck::Deck& deck, const BnesLayout& layout) {
  deck::Deck base = deck;
  base.title = "baseline (BNES masses, chords and sliders removed) of: " + deck.title;

  IdMap point_ids, line_ids;
  base.points.clear();
  for (const deck::Point& point : deck.points) {
    if (layout.points.count(point.id)) continue;
    deck::Point kept = point;
    kept.id = static_cast<int>(base.points.size()) + 1;
    point_ids[point.id] = kept.id;
    base.points.push_back(kept);
  }
  auto remap_end = [&](deck::LineEnd end) {
    if (end.kind != deck::LineEnd::Kind::Point) return end;
    if (auto it = point_ids.find(end.id); it != point_ids.end()) end.id = it->second;
    return end;
  };
  base.lines.clear();
  for (const deck::Line& line : deck.lines) {
    if (layout.is_chord(line.id)) continue;
    deck::Line kept = line;
    kept.id = static_cast<int>(base.lines.size()) + 1;
    line_ids[line.id] = kept.id;
    kept.end_a = remap_end(line.end_a);
    kept.end_b = remap_end(line.end_b);
    base.lines.push_back(kept);
  }
  base.sliders.clear();
  for (const deck::Slider& slider : deck.sliders) {
    if (layout.sliders.count(slider.id) || !point_ids.count(slider.point_id)) continue;
    deck::Slider kept = slider;
    kept.id = static_cast<int>(base.sliders.size()) + 1;
    kept.point_id = point_ids[slider.point_id];
    base.sliders.push_back(kept);
  }
  std::erase_if(base.line_types,
                [&](const deck::LineType& type) { return layout.chord_line_types.count(type.name) > 0; });
  base.outputs.clear();
  for (const std::string& channel : deck.outputs) {
    if (auto kept = remap_channel(channel, line_ids, point_ids)) base.outputs.push_back(*kept);
  }
  return base;
}

}  // namespace vivfarm::study
