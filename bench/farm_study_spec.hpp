// The study spec the farm benchmarks run: the test deck with three BNES (P1), six design
// variables (three masses, three chord EAs on a log scale) and their chords' damping, as the
// farm tests' study (tests/farm/farm_study.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>

namespace vivfarm::bench {

inline std::string farm_study_spec(const std::string& name, long designs, double t_end, std::uint64_t seed) {
  const std::filesystem::path deck =
      std::filesystem::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat";
  std::ostringstream spec;
  spec.precision(17);
  spec << "name = \"" << name << "\"\nseed = " << seed << "\ndeck = \"" << deck.string()
       << "\"\nmass_matching = true\n[simulation]\nt_end = " << t_end << "\nscheme = \"auto\"\n[metrics]\n"
       << "window = [0.0, " << t_end << "]\n[sampling]\nn_designs = " << designs << "\n";
  for (int k = 1; k <= 3; ++k)
    spec << "[[variable]]\nname = \"M" << k << "\"\ntarget = \"point." << k + 2
         << ".mass\"\nmin = 3.0\nmax = 5.0\n";
  for (int k = 1; k <= 3; ++k)
    spec << "[[variable]]\nname = \"EA" << k << "\"\ntarget = \"line_type.bungee" << k
         << ".EA\"\nmin = 1e6\nmax = 1e10\nscale = \"log10\"\n";
  for (int k = 1; k <= 3; ++k)
    spec << "[[derived]]\ntarget = \"line_type.bungee" << k << ".BA\"\nexpr = \"max(EA" << k
         << "/1e6, 300)\"\n";
  return spec.str();
}

}  // namespace vivfarm::bench
