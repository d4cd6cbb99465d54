// Internal to coordinator/: at most one log line a second for each kind of refusal, so that
// a peer sending garbage as fast as it can cannot fill the disk the database is on. The
// counts (live status) stay exact; a line says how many like it were left out before it.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>

namespace vivfarm::coordinator {

class RefusalLog {
 public:
  // nullopt: leave this line out (counted); else log it, with the number left out since the
  // last line of its kind.
  std::optional<std::uint64_t> admit(const std::string& kind) {
    const auto now = std::chrono::steady_clock::now();
    Kind& k = kinds_[kind];
    if (k.logged && now - k.last < std::chrono::seconds(1)) {
      ++k.left_out;
      return std::nullopt;
    }
    k.logged = true;
    k.last = now;
    const std::uint64_t left_out = k.left_out;
    k.left_out = 0;
    return left_out;
  }
  // " (N like it not logged)" or "".
  static std::string note(std::uint64_t left_out) {
    return left_out == 0 ? std::string()
                         : " (" + std::to_string(left_out) + " like it in the last second not logged)";
  }

 private:
  struct Kind {
    bool logged = false;
    std::chrono::steady_clock::time_point last{};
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
