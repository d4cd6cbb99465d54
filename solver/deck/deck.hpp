// A MoorDyn v2 input file ("deck") as read, before any model is built from it.
// Plain data: the reader fills it, study overrides edit it, the model builder
// consumes it. Units are SI; z is up, the free surface is z = 0.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace vivfarm::deck {

using Vec3 = std::array<double, 3>;

// Where a record came from, for error messages ("file:line").
struct SourceLoc {
  std::string file;
  int line = 0;  // 1-based; 0 when the record was made in code
};

struct LineType {
  std::string name;
  double diameter = 0;         // m, volume-equivalent diameter
  double mass_per_length = 0;  // kg/m, dry
  double EA = 0;               // N, axial stiffness
  double BA = 0;               // N s, axial damping; < 0: -zeta, a ratio of segment critical damping
  double EI = 0;               // N m^2, bending stiffness
  double Cd = 0;               // -, transverse drag coefficient
  double Ca = 0;               // -, transverse added-mass coefficient
  double CdAx = 0;             // -, tangential drag coefficient
  double CaAx = 0;             // -, tangential added-mass coefficient
  bool has_viv = false;        // true when the Cl column was given
  double Cl = 0;               // -, VIV lift coefficient
  double dF = 0.08;            // -, Thorsen synchronisation bandwidth
  double cF = 0.18;            // -, Thorsen free-shedding frequency factor (Strouhal-like)
  SourceLoc loc;
};

struct RodType {
  std::string name;
  double diameter = 0;          // m
  double mass_per_length = 0;   // kg/m
  double Cd = 0, Ca = 0;        // -, transverse coefficients
  double CdEnd = 0, CaEnd = 0;  // -, end-face coefficients
  SourceLoc loc;
};

// How a body, rod or point is held.
enum class Attachment { Fixed, Free, Coupled, Pinned, Body };

struct Body {
  int id = 0;
  Attachment attachment = Attachment::Fixed;  // Fixed is all the solver simulates
  std::array<double, 6> pose{};               // m, m, m, deg, deg, deg: x y z roll pitch yaw
  double mass = 0;                            // kg
  Vec3 cg{};                                  // m, body frame
  Vec3 inertia{};                             // kg m^2
  double volume = 0;                          // m^3
  Vec3 CdA{};                                 // m^2
  Vec3 Ca{};                                  // -
  SourceLoc loc;
};

struct Rod {
  int id = 0;
  std::string type;  // RodType name
  Attachment attachment = Attachment::Fixed;
  int body_id = 0;        // when attachment == Body
  Vec3 end_a{}, end_b{};  // m, as the deck gives them (body frame for Body rods)
  int num_segs = 1;
  std::string outputs;  // MoorDyn output flags, e.g. "pv"
  SourceLoc loc;
};

struct Point {
  int id = 0;
  Attachment attachment = Attachment::Fixed;
  int body_id = 0;    // when attachment == Body
  Vec3 pos{};         // m (body frame for Body points)
  double mass = 0;    // kg
  double volume = 0;  // m^3
  double CdA = 0;     // m^2
  double Ca = 0;      // -
  SourceLoc loc;
};

// One end of a line: a point, or end A / end B of a rod.
struct LineEnd {
  enum class Kind { Point, RodA, RodB };
  Kind kind = Kind::Point;
  int id = 0;  // point id or rod id
};

struct Line {
  int id = 0;
  std::string type;  // LineType name
  LineEnd end_a, end_b;
  double unstretched_length = 0;  // m
  int num_segs = 1;
  std::string outputs;  // MoorDyn output flags, e.g. "pvVD", "-" for none
  SourceLoc loc;
};

// vivfarm extension: a free point constrained to slide along one rod-local
// transverse direction n = normalize(d - (d.e) e) (docs/model-equations.md section 3).
struct Slider {
  int id = 0;
  int point_id = 0;
  int rod_id = 0;
  Vec3 ref_dir{0, 1, 0};  // d, global; default +y
  SourceLoc loc;
};

// The OPTIONS section. Defaults are MoorDyn v2's; `given` records which
// keywords the deck set (canonical names), `unknown` what the solver ignores.
struct Options {
  // s, the time step as the deck gives it (given["dtM"]); without one a run steps at
  // MoorDyn's CFL step (deck_time_step.hpp; which rule applies: run/step_plan.hpp).
  double dtM = 0.001;
  double CFL = 0.5;             // -, MoorDyn's Courant factor, used only when dtM is not given
  std::string tScheme = "RK2";  // MoorDyn scheme name as written
  double g = 9.80665;           // m/s^2
  double WtrDpth = 0;           // m, positive; 0 means "not given"
  double WtrDnsty = 1025;       // kg/m^3
  int Currents = 0;             // 0 none, 1 steady profile file, 2 dynamic profile file
  double kBot = 3.0e6;          // Pa/m, seabed stiffness
  double cBot = 3.0e5;          // Pa s/m, seabed damping
  double dtIC = 1.0;            // s, IC convergence check period
  double TmaxIC = 120;          // s, max IC relaxation time; 0 = no relaxation
  double CdScaleIC = 5;         // -, drag scale during IC relaxation
  double threshIC = 0.001;      // -, relative tension change for IC convergence
  int ICgenDynamic = 0;
  double dtOut = 0;                // s, output period; 0 = every step
  double FrictionCoefficient = 0;  // -, seabed Coulomb friction mu_kinetic
  double FricDamp = 200;           // -, seabed friction damping (MoorDyn's FricDamp)
  double StatDynFricScale = 1.0;   // -, static/kinetic friction ratio
  int writeLog = 0;
  // MoorDyn's fileIC (alias ICfile): a state MoorDyn saved (MoorDyn_SaveState, MoorPy's
  // moorpy_ic), a path relative to the deck's folder, loaded over the start geometry before
  // the relaxation (run/ic_file.hpp). Empty: none.
  std::string fileIC;
  std::map<std::string, std::string> given;   // canonical keyword -> raw value text
  std::map<std::string, SourceLoc> given_at;  // canonical keyword -> the row that gave it
  std::map<std::string, SourceLoc> unknown;   // keyword as written -> where
  // The OPTIONS header row (line 0 when the deck has none): where a note on an option the
  // deck leaves out points (the CFL step that stands in for dtM).
  SourceLoc section_at;
};

struct Deck {
  std::filesystem::path path;  // the file it was read from (empty if from text)
  std::string title;           // second line of the file
  std::vector<LineType> line_types;
  std::vector<RodType> rod_types;
  std::vector<Body> bodies;
  std::vector<Rod> rods;
  std::vector<Point> points;
  std::vector<Line> lines;
  std::vector<Slider> sliders;
  Options options;
  std::vector<std::string> outputs;   // OUTPUTS channel names, as written
  std::vector<std::string> warnings;  // non-fatal findings, "file:line: message"

  const LineType* find_line_type(const std::string& name) const;
  const RodType* find_rod_type(const std::string& name) const;
  const Point* find_point(int id) const;
  const Rod* find_rod(int id) const;
  // "file:line" of the row that gave an OPTIONS keyword (canonical name), or the deck's
  // path when it gave none.
  std::string option_row(const std::string& keyword) const;
  LineType* find_line_type(const std::string& name);
  Point* find_point(int id);
  Rod* find_rod(int id);
};

}  // namespace vivfarm::deck
