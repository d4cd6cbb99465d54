#include "solver/deck/deck_writer.hpp"

#include <algorithm>

#include "base/text.hpp"
#include "solver/deck/internal/deck_options.hpp"
#include "solver/deck/internal/deck_sliders.hpp"
#include "solver/deck/internal/deck_words.hpp"

namespace vivfarm::deck {
namespace {

using Cells = std::vector<std::string>;

std::string num(double v) { return text::format_real(v); }

// A section's header rows and data rows, written as aligned columns.
class Table {
 public:
  Table(Cells names, Cells units) {
    rows_.push_back(std::move(names));
    rows_.push_back(std::move(units));
  }
  void add(Cells row) { rows_.push_back(std::move(row)); }
  void write(std::string& out) const {
    std::vector<std::size_t> width;
    for (const Cells& r : rows_) {
      if (width.size() < r.size()) width.resize(r.size(), 0);
      for (std::size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], r[i].size());
    }
    for (const Cells& r : rows_) {
      std::string line;
      for (std::size_t i = 0; i < r.size(); ++i) {
        line += r[i];
        if (i + 1 < r.size()) line.append(width[i] - r[i].size() + 2, ' ');
      }
      out += line + "\n";
    }
  }

 private:
  std::vector<Cells> rows_;
};

void section_line(std::string& out, std::string_view name) {
  std::string line = "---------------------- " + std::string(name) + " ";
  if (line.size() < 78) line.append(78 - line.size(), '-');
  out += line + "\n";
}

std::string bar3(const Vec3& v) { return num(v[0]) + "|" + num(v[1]) + "|" + num(v[2]); }

void write_line_types(std::string& out, const Deck& d) {
  const LineType defaults;
  const bool any_viv = std::any_of(d.line_types.begin(), d.line_types.end(), [&](const LineType& t) {
    return t.has_viv || t.dF != defaults.dF || t.cF != defaults.cF;
  });
  Cells names{"TypeName", "Diam", "Mass/m", "EA", "BA/-zeta", "EI", "Cd", "Ca", "CdAx", "CaAx"};
  Cells units{"(name)", "(m)", "(kg/m)", "(N)", "(N-s/-)", "(N-m^2)", "(-)", "(-)", "(-)", "(-)"};
  if (any_viv) {
    names.insert(names.end(), {"Cl", "dF", "cF"});
    units.insert(units.end(), {"(-)", "(-)", "(-)"});
  }
  Table t(names, units);
  for (const LineType& lt : d.line_types) {
    Cells row{lt.name,     num(lt.diameter), num(lt.mass_per_length),
              num(lt.EA),  num(lt.BA),       num(lt.EI),
              num(lt.Cd),  num(lt.Ca),       num(lt.CdAx),
              num(lt.CaAx)};
    if (lt.has_viv || lt.dF != defaults.dF || lt.cF != defaults.cF)
      row.insert(row.end(), {num(lt.Cl), num(lt.dF), num(lt.cF)});
    t.add(row);
  }
  section_line(out, "LINE TYPES");
  t.write(out);
}

void write_rod_types(std::string& out, const Deck& d) {
  Table t({"TypeName", "Diam", "Mass/m", "Cd", "Ca", "CdEnd", "CaEnd"},
          {"(name)", "(m)", "(kg/m)", "(-)", "(-)", "(-)", "(-)"});
  for (const RodType& rt : d.rod_types)
    t.add({rt.name, num(rt.diameter), num(rt.mass_per_length), num(rt.Cd), num(rt.Ca), num(rt.CdEnd),
           num(rt.CaEnd)});
  section_line(out, "ROD TYPES");
  t.write(out);
}

void write_bodies(std::string& out, const Deck& d) {
  Table t({"ID", "Attachment", "X0", "Y0", "Z0", "r0", "p0", "y0", "Mass", "CG", "I", "Volume", "CdA", "Ca"},
          {"(#)", "(word)", "(m)", "(m)", "(m)", "(deg)", "(deg)", "(deg)", "(kg)", "(m)", "(kg-m^2)",
           "(m^3)", "(m^2)", "(-)"});
  for (const Body& b : d.bodies) {
    Cells row{std::to_string(b.id), attachment_word(Holder::Body, b.attachment, 0)};
    for (double p : b.pose) row.push_back(num(p));
    row.insert(row.end(), {num(b.mass), bar3(b.cg), bar3(b.inertia), num(b.volume), bar3(b.CdA), bar3(b.Ca)});
    t.add(row);
  }
  section_line(out, "BODIES");
  t.write(out);
}

void write_rods(std::string& out, const Deck& d) {
  Table t({"ID", "RodType", "Attachment", "Xa", "Ya", "Za", "Xb", "Yb", "Zb", "NumSegs", "RodOutputs"},
          {"(#)", "(name)", "(word/ID)", "(m)", "(m)", "(m)", "(m)", "(m)", "(m)", "(-)", "(-)"});
  for (const Rod& r : d.rods)
    t.add({std::to_string(r.id), r.type, attachment_word(Holder::Rod, r.attachment, r.body_id),
           num(r.end_a[0]), num(r.end_a[1]), num(r.end_a[2]), num(r.end_b[0]), num(r.end_b[1]),
           num(r.end_b[2]), std::to_string(r.num_segs), r.outputs.empty() ? "-" : r.outputs});
  section_line(out, "RODS");
  t.write(out);
}

void write_points(std::string& out, const Deck& d) {
  Table t({"ID", "Attachment", "X", "Y", "Z", "Mass", "Volume", "CdA", "Ca"},
          {"(#)", "(word)", "(m)", "(m)", "(m)", "(kg)", "(m^3)", "(m^2)", "(-)"});
  for (const Point& p : d.points)
    t.add({std::to_string(p.id), attachment_word(Holder::Point, p.attachment, p.body_id), num(p.pos[0]),
           num(p.pos[1]), num(p.pos[2]), num(p.mass), num(p.volume), num(p.CdA), num(p.Ca)});
  section_line(out, "POINTS");
  t.write(out);
}

void write_lines(std::string& out, const Deck& d) {
  Table t({"ID", "LineType", "AttachA", "AttachB", "UnstrLen", "NumSegs", "LineOutputs"},
          {"(#)", "(name)", "(ID)", "(ID)", "(m)", "(-)", "(-)"});
  for (const Line& l : d.lines)
    t.add({std::to_string(l.id), l.type, line_end_word(l.end_a), line_end_word(l.end_b),
           num(l.unstretched_length), std::to_string(l.num_segs), l.outputs.empty() ? "-" : l.outputs});
  section_line(out, "LINES");
  t.write(out);
}

void write_sliders(std::string& out, const Deck& d) {
  Table t({"ID", "Point", "Rod", "RefDir"}, {"(#)", "(ID)", "(ID)", "(-)"});
  for (const Slider& s : d.sliders)
    t.add({std::to_string(s.id), std::to_string(s.point_id), std::to_string(s.rod_id),
           ref_dir_word(s.ref_dir)});
  section_line(out, "SLIDERS");
  t.write(out);
}

void write_options(std::string& out, const Deck& d) {
  const Options defaults;
  section_line(out, "OPTIONS");
  std::vector<std::pair<std::string, std::string>> rows;
  for (const OptionSpec& spec : option_table()) {
    const std::string value = option_text(d.options, spec);
    const bool given = d.options.given.count(std::string(spec.name)) > 0;
    if (!given && value == option_text(defaults, spec)) continue;
    // Without dtM a run takes the CFL step from the line types as they are (a study may
    // change EA): no step is written for it.
    if (!given && spec.name == "dtM") continue;
    rows.emplace_back(value, std::string(spec.name));
  }
  std::size_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.first.size());
  for (const auto& [value, name] : rows)
    out += value + std::string(width - value.size() + 3, ' ') + name + "\n";
}

}  // namespace

std::string write_deck(const Deck& d) {
  std::string out;
  out += "--------------------- MoorDyn Input File ------------------------------------\n";
  out += d.title + "\n";
  write_line_types(out, d);
  if (!d.rod_types.empty()) write_rod_types(out, d);
  if (!d.bodies.empty()) write_bodies(out, d);
  if (!d.rods.empty()) write_rods(out, d);
  if (!d.points.empty()) write_points(out, d);
  write_lines(out, d);
  if (!d.sliders.empty()) write_sliders(out, d);
  write_options(out, d);
  section_line(out, "OUTPUTS");
  for (const std::string& channel : d.outputs) out += channel + "\n";
  out += "------------------------- need this line ------------------------------------\n";
  return out;
}

}  // namespace vivfarm::deck
