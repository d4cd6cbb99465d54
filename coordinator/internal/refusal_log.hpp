// Internal to coordinator/: at most a few log lines a second for each kind of refusal (and
// of anything else a peer can make the coordinator say, as often as it likes), so that a
// peer sending garbage as fast as it can cannot fill the disk the database is on. The counts
// (live status) stay exact; a line says how many like it were left out before it, and the
// tick says how many were left out after the last one.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace vivfarm::coordinator {

class RefusalLog {
 public:
  // nullopt: leave this line out (counted); else log it, with the number left out since the
  // last line of its kind. At most `per_second` lines of a kind in any one second.
  std::optional<std::uint64_t> admit(const std::string& kind, int per_second = 1) {
    const auto now = std::chrono::steady_clock::now();
    Kind& k = kinds_[kind];
    if (k.logged > 0 && now - k.window < std::chrono::seconds(1) && k.logged >= per_second) {
      ++k.left_out;
      return std::nullopt;
    }
    if (k.logged == 0 || now - k.window >= std::chrono::seconds(1)) {
      k.window = now;
      k.logged = 0;
    }
    ++k.logged;
    const std::uint64_t left_out = k.left_out;
    k.left_out = 0;
    return left_out;
  }
  // Kinds whose last window has closed with lines left out, and how many; those counts are
  // then spent. Said once the flood stops, so that its last second is not silent.
  std::vector<std::pair<std::string, std::uint64_t>> overdue() {
    const auto now = std::chrono::steady_clock::now();
    std::vector<std::pair<std::string, std::uint64_t>> out;
    for (auto& [kind, k] : kinds_) {
      if (k.left_out == 0 || now - k.window < std::chrono::seconds(1)) continue;
      out.emplace_back(kind, k.left_out);
      k.left_out = 0;
    }
    return out;
  }
  // " (N like it not logged)" or "".
  static std::string note(std::uint64_t left_out) {
    return left_out == 0 ? std::string()
                         : " (" + std::to_string(left_out) + " like it in the last second not logged)";
  }

 private:
  struct Kind {
    int logged = 0;                                  // lines in the current window
    std::chrono::steady_clock::time_point window{};  // when the current one-second window began
    std::uint64_t left_out = 0;
  };
  std::unordered_map<std::string, Kind> kinds_;
};

// Peer text for a log line or the database: at most `max` bytes, every byte outside printable
// ASCII as '?', and "..." when cut. A newline in a peer's name must not forge a log line.
inline std::string printable(const std::string& text, std::size_t max = 64) {
  std::string out = text.substr(0, max);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return text.size() > max ? out + "..." : out;
}

}  // namespace vivfarm::coordinator
