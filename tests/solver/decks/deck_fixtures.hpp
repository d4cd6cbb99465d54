// Shared fixtures for the deck tests: the reference decks' paths and a small
// BNES deck whose line numbers the error tests quote.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vivfarm::testing {

inline std::filesystem::path reference_deck(const std::string& name) {
  return std::filesystem::path(VIVFARM_SHARED_DIR) / "reference" / name / (name + ".dat");
}

inline std::filesystem::path example_deck(const std::string& profile, const std::string& file) {
  return std::filesystem::path(VIVFARM_SOURCE_DIR) / "examples" / "decks" / profile / file;
}

// One free rod, a 4 kg mass on two chords, the cable split at the rod.
// Line numbers (1-based) matter: tests name them.
inline constexpr std::string_view kSmallDeck =
    "--------------------- MoorDyn Input File ------------------------------------\n"   // 1
    "small test deck\n"                                                                 // 2
    "---------------------- LINE TYPES -------------------------------------------\n"   // 3
    "TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx\n"                             // 4
    "(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)\n"                           // 5
    "cable 0.076 4.73 9e6 -1 71e3 1.2 1.0 0.0 0.0\n"                                    // 6
    "chord 0.0001 1e-6 1e6 300 0 0 0 0 0\n"                                             // 7
    "---------------------- ROD TYPES --------------------------------------------\n"   // 8
    "TypeName Diam Mass/m Cd Ca CdEnd CaEnd\n"                                          // 9
    "(name) (m) (kg/m) (-) (-) (-) (-)\n"                                               // 10
    "bnesrod 0.076 4.73 1.2 1.0 0.0 0.0\n"                                              // 11
    "---------------------- RODS -------------------------------------------------\n"   // 12
    "ID RodType Attachment Xa Ya Za Xb Yb Zb NumSegs RodOutputs\n"                      // 13
    "(#) (name) (word/ID) (m) (m) (m) (m) (m) (m) (-) (-)\n"                            // 14
    "1 bnesrod Free 0 0 -12.000965 0 0 -12.999035 2 pv\n"                               // 15
    "---------------------- POINTS -----------------------------------------------\n"   // 16
    "ID Attachment X Y Z Mass Volume CdA Ca\n"                                          // 17
    "(#) (word) (m) (m) (m) (kg) (m^3) (m^2) (-)\n"                                     // 18
    "1 Fixed 0 0 -25 0 0 0 0\n"                                                         // 19
    "2 Fixed 0 0 0 0 0 0 0\n"                                                           // 20
    "3 Free 0 0.031049457 -12.5 4 0 0 0\n"                                              // 21
    "---------------------- LINES ------------------------------------------------\n"   // 22
    "ID LineType AttachA AttachB UnstrLen NumSegs LineOutputs\n"                        // 23
    "(#) (name) (ID) (ID) (m) (-) (-)\n"                                                // 24
    "1 cable 1 R1B 12.5 20 pvVD\n"                                                      // 25
    "2 cable R1A 2 12.0 20 pvVD\n"                                                      // 26
    "3 chord R1A 3 0.5 1 -\n"                                                           // 27
    "4 chord R1B 3 0.5 1 -\n"                                                           // 28
    "---------------------- OPTIONS ----------------------------------------------\n"   // 29
    "0.0001 dtM\n"                                                                      // 30
    "25 WtrDpth\n"                                                                      // 31
    "2 Currents\n"                                                                      // 32
    "---------------------- OUTPUTS ----------------------------------------------\n"   // 33
    "FAIRTEN2\n"                                                                        // 34
    "ANCHTEN1\n"                                                                        // 35
    "------------------------- need this line ------------------------------------\n";  // 36

// kSmallDeck with the first occurrence of `from` replaced by `to`.
inline std::string small_deck_with(std::string_view from, std::string_view to) {
  std::string deck(kSmallDeck);
  const std::size_t at = deck.find(from);
  if (at == std::string::npos) throw std::logic_error("fixture text not found: " + std::string(from));
  deck.replace(at, from.size(), to);
  return deck;
}

// The SLIDERS section to insert before OPTIONS (it adds 4 lines: 29-32).
inline std::string small_deck_with_slider(std::string_view row) {
  return small_deck_with("---------------------- OPTIONS",
                         "---------------------- SLIDERS ---------------------------------------------\n"
                         "ID Point Rod RefDir\n"
                         "(#) (ID) (ID) (-)\n" +
                             std::string(row) + "\n---------------------- OPTIONS");
}

}  // namespace vivfarm::testing
