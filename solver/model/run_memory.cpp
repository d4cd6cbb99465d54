#include "solver/model/run_memory.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

#include "base/text.hpp"
#include "solver/model/model.hpp"

namespace vivfarm::model {
namespace {

// The most state vectors a run holds at once: RK4's four stages and its stage state, the
// step's start and derivative, the state itself, the static relaxation's sum, mean, rest and
// derivative, the auto plan's power iteration, with room for the outputs' copies.
constexpr double kStateCopies = 16;

// Per node of a line or rod: the evaluation's vectors (positions, velocities, tangents,
// forces, drag, lift, accelerations, damping and cross-flow; the segments' directions), its
// mass matrix, a dozen scalars (lengths, phase sines and cosines, rates) and the VIV memory.
constexpr double kBytesPerNode = 12.0 * sizeof(Vec3) + sizeof(Mat3) + 16.0 * sizeof(double);

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

std::string gigabytes(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g GB", bytes / 1e9);
  return buf;
}

std::string whole(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.0f", v);
  return buf;
}

}  // namespace

RunMemory run_memory(const deck::Deck& deck) {
  double values = 0, nodes = 0;
  for (const auto& l : deck.lines) {
    const double inner = l.num_segs > 1 ? static_cast<double>(l.num_segs) - 1 : 0.0;
    const auto* type = deck.find_line_type(l.type);
    const bool viv = type != nullptr && type->has_viv && type->Cl > 0;
    values += inner * (viv ? 6 + 3 : 6);  // r, v; the lift phase and two mean squares
    nodes += static_cast<double>(l.num_segs) + 1;
  }
  for (const auto& p : deck.points)
    if (p.attachment == deck::Attachment::Free) values += 6;
  for (const auto& r : deck.rods) {
    if (r.attachment == deck::Attachment::Free) values += 12;
    nodes += static_cast<double>(r.num_segs) + 1;
  }
  values += 2.0 * static_cast<double>(deck.sliders.size());
  return {values, kStateCopies * sizeof(double) * values + kBytesPerNode * nodes};
}

std::optional<Error> run_memory_problem(const deck::Deck& deck) {
  const RunMemory need = run_memory(deck);
  const double machine = physical_memory_bytes();
  const bool too_many = need.state_values > kMaxStateValues;
  if (!too_many && !(machine > 0 && need.bytes > kMemoryShare * machine)) return std::nullopt;
  // The row to blame: the line or rod with the most segments.
  std::string row = deck.path.string() + ": ";
  int most = 0;
  for (const auto& l : deck.lines)
    if (l.num_segs > most) {
      most = l.num_segs;
      row = text::located(
          l.loc.file, l.loc.line,
          "line " + std::to_string(l.id) + ": NumSegs " + std::to_string(l.num_segs) + " makes ");
    }
  for (const auto& r : deck.rods)
    if (r.num_segs > most) {
      most = r.num_segs;
      row = text::located(
          r.loc.file, r.loc.line,
          "rod " + std::to_string(r.id) + ": NumSegs " + std::to_string(r.num_segs) + " makes ");
    }
  const std::string limit = too_many
                                ? "more than the " + whole(kMaxStateValues) + " state values vivfarm runs"
                                : "more than half of this machine's " + gigabytes(machine) + " of memory";
  return Error{row + "a model of " + whole(need.state_values) + " state values, about " +
               gigabytes(need.bytes) + " to run: " + limit + "; use fewer segments"};
}

}  // namespace vivfarm::model
