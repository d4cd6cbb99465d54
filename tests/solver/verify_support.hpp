// Shared pieces of the verification tests (docs/verification.md): decks written
// as text in MoorDyn v2 format, a model and system built from them, and plain
// time loops over the solver's own steppers.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "solver/current/current_field.hpp"
#include "solver/deck/deck_reader.hpp"
#include "solver/integrate/stepper.hpp"
#include "solver/model/model_builder.hpp"
#include "solver/physics/system.hpp"

namespace vivfarm::verify {

using model::Vec3;
using physics::StateVec;

// Full precision, so that a deck states exactly the number the test reasons with.
inline std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A MoorDyn v2 deck assembled section by section. Rows are written as given;
// each section gets MoorDyn's dashed title line and two header rows.
struct DeckText {
  std::vector<std::string> line_types, rod_types, bodies, rods, points, lines, sliders;
  std::vector<std::string> options;  // "value keyword"

  std::string str() const {
    std::string t =
        "--------------------- MoorDyn Input File ------------------------------------\n"
        "verification deck\n";
    const auto section = [&](const char* title, const char* names, const char* units,
                             const std::vector<std::string>& rows) {
      if (rows.empty()) return;
      t += std::string("---------------------- ") + title + " ----------------------\n";
      t += std::string(names) + "\n" + units + "\n";
      for (const auto& r : rows) t += r + "\n";
    };
    section("LINE TYPES", "TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx",
            "(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)", line_types);
    section("ROD TYPES", "TypeName Diam Mass/m Cd Ca CdEnd CaEnd", "(name) (m) (kg/m) (-) (-) (-) (-)",
            rod_types);
    section("BODIES", "ID Attachment X0 Y0 Z0 r0 p0 y0 Mass CG I Volume CdA Ca",
            "(#) (word) (m) (m) (m) (deg) (deg) (deg) (kg) (m) (kg-m^2) (m^3) (m^2) (-)", bodies);
    section("RODS", "ID RodType Attachment Xa Ya Za Xb Yb Zb NumSegs RodOutputs",
            "(#) (name) (word/ID) (m) (m) (m) (m) (m) (m) (-) (-)", rods);
    section("POINTS", "ID Attachment X Y Z Mass Volume CdA Ca", "(#) (word) (m) (m) (m) (kg) (m^3) (m^2) (-)",
            points);
    section("LINES", "ID LineType AttachA AttachB UnstrLen NumSegs LineOutputs",
            "(#) (name) (ID) (ID) (m) (-) (-)", lines);
    section("SLIDERS", "ID Point Rod RefDir", "(#) (ID) (ID) (-)", sliders);
    t += "---------------------- OPTIONS ----------------------------------------------\n";
    for (const auto& o : options) t += o + "\n";
    t += "------------------------- need this line ------------------------------------\n";
    return t;
  }
};

// `TypeName Diam Mass/m EA BA EI Cd Ca CdAx CaAx`: 10 columns, no VIV.
inline std::string line_type(const std::string& name, double d, double w, double EA, double BA, double EI,
                             double Cd, double Ca, double CdAx, double CaAx) {
  return name + " " + num(d) + " " + num(w) + " " + num(EA) + " " + num(BA) + " " + num(EI) + " " + num(Cd) +
         " " + num(Ca) + " " + num(CdAx) + " " + num(CaAx);
}

inline std::string point_row(int id, const std::string& attachment, const Vec3& r, double mass, double volume,
                             double CdA, double Ca) {
  return std::to_string(id) + " " + attachment + " " + num(r.x()) + " " + num(r.y()) + " " + num(r.z()) +
         " " + num(mass) + " " + num(volume) + " " + num(CdA) + " " + num(Ca);
}

inline std::string line_row(int id, const std::string& type, const std::string& a, const std::string& b,
                            double length, int segs) {
  return std::to_string(id) + " " + type + " " + a + " " + b + " " + num(length) + " " +
         std::to_string(segs) + " -";
}

inline std::string rod_row(int id, const std::string& type, const std::string& attachment, const Vec3& a,
                           const Vec3& b, int segs) {
  return std::to_string(id) + " " + type + " " + attachment + " " + num(a.x()) + " " + num(a.y()) + " " +
         num(a.z()) + " " + num(b.x()) + " " + num(b.y()) + " " + num(b.z()) + " " + std::to_string(segs) +
         " -";
}

// A deck read and built into a model and a system. The model lives on the
// heap because the system keeps a reference to it.
class Rig {
 public:
  explicit Rig(const std::string& text, const current::CurrentField& current = {}) {
    auto d = deck::read_deck_text(text, "verify.dat");
    if (!d) {
      error_ = d.error().message;
      return;
    }
    build(std::move(*d), current);
  }
  // From a deck already read (and perhaps edited in code).
  explicit Rig(deck::Deck d, const current::CurrentField& current = {}) { build(std::move(d), current); }
  bool ok() const { return sys_ != nullptr; }
  const std::string& error() const { return error_; }
  const deck::Deck& deck() const { return deck_; }
  model::Model& model() { return *model_; }
  physics::System& sys() { return *sys_; }

  // Index into Model::lines of the deck's line `id`.
  int line_index(int id) const {
    for (size_t k = 0; k < model_->lines.size(); ++k)
      if (model_->lines[k].deck_id == id) return static_cast<int>(k);
    return -1;
  }

 private:
  void build(deck::Deck d, const current::CurrentField& current) {
    deck_ = std::move(d);
    auto m = model::build_model(deck_, current);
    if (!m) {
      error_ = m.error().message;
      return;
    }
    model_ = std::make_unique<model::Model>(std::move(*m));
    sys_ = std::make_unique<physics::System>(*model_);
  }

  std::string error_;
  deck::Deck deck_;
  std::unique_ptr<model::Model> model_;
  std::unique_ptr<physics::System> sys_;
};

// One of the solver's steppers with VIV off unless asked (the tests that use
// it have no lift anyway; 10-column line types).
inline std::unique_ptr<integrate::Stepper> stepper(const std::string& scheme, double dt,
                                                   bool viv_on = false) {
  integrate::StepSettings s;
  s.dt = dt;
  s.viv_on = viv_on;
  const auto known = integrate::parse_scheme(scheme);
  EXPECT_TRUE(known.has_value()) << scheme;
  if (!known) return nullptr;
  auto made = integrate::make_stepper(*known, s);
  EXPECT_TRUE(made.ok()) << (made.ok() ? "" : made.error().message);
  return made.ok() ? std::move(*made) : nullptr;
}

// Position scalars of internal node i (1..N-1) of line k in the state.
inline int node_offset(const model::Model& m, int k, int i) {
  return m.lines[static_cast<size_t>(k)].state_offset + 3 * (i - 1);
}

}  // namespace vivfarm::verify
