#include "report/html_page.hpp"

#include <cmath>
#include <cstdio>

#include "report/figures.hpp"
#include "results/csv_format.hpp"

namespace vivfarm::report {
namespace {

std::string esc(const std::string& s) { return xml_escape(s); }

// A number as a reader reads it (4 significant digits), its exact value in data-value.
std::string cell(double v, const char* unit_class = "") {
  if (!std::isfinite(v)) return "<td class=\"na\">n/a</td>";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return std::string("<td class=\"num") + (*unit_class ? std::string(" ") + unit_class : "") +
         "\" data-value=\"" + results::csv::number(v) + "\">" + buf + "</td>";
}

std::string percent_cell(double v) {
  if (!std::isfinite(v)) return "<td class=\"na\">n/a</td>";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%+.2f %%", v);
  return std::string("<td class=\"num ") +
         (v < 0   ? "better"
          : v > 0 ? "worse"
                  : "") +
         "\" data-value=\"" + results::csv::number(v) + "\">" + buf + "</td>";
}

// 1.39 x 10^6, as the paper's tables write a stiffness.
std::string scientific_cell(double v) {
  if (!std::isfinite(v)) return "<td class=\"na\">n/a</td>";
  if (v == 0) return "<td class=\"num\" data-value=\"0\">0</td>";
  const int e = static_cast<int>(std::floor(std::log10(std::abs(v))));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g &times; 10<sup>%d</sup>", v / std::pow(10.0, e), e);
  return std::string("<td class=\"num\" data-value=\"") + results::csv::number(v) + "\">" + buf + "</td>";
}

std::string objective_heading(const StudyDigest& d, std::size_t k) {
  const std::string& name = d.objective_names[k];
  if (k >= 2 && k - 2 < d.sensor_z.size()) return name + " (m, z " + depth_text(d.sensor_z[k - 2]) + " m)";
  return name + " (J)";
}

const char* kStyle = R"(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 24px auto; max-width: 1240px; color: #111; padding: 0 16px; }
h1 { font-size: 24px; margin-bottom: 4px; }
h2 { font-size: 19px; margin-top: 34px; border-bottom: 1px solid #ccc; padding-bottom: 3px; }
p.meta { color: #555; margin-top: 0; }
table { border-collapse: collapse; margin: 8px 0 12px 0; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: left; }
th { background: #f3f3f3; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
td.better { color: #1a7f37; }
td.worse { color: #b42318; }
td.na { color: #888; }
ul.missing li { color: #8a4b00; }
figure { margin: 12px 0 24px 0; }
figure svg { max-width: 100%; height: auto; }
figcaption { color: #333; font-size: 14px; max-width: 1100px; }
figcaption a { margin-left: 6px; }
.note { color: #555; }
)";

void selected_section(std::string& out, const ReportContent& c) {
  const StudyDigest& d = *c.digest;
  out += "<h2 id=\"selected\">The selected design</h2>\n";
  const DesignPoint* s = d.selected ? d.design(*d.selected) : nullptr;
  if (!s) {
    out += "<p class=\"note\">No design is selected yet.</p>\n";
    return;
  }
  out += "<p>Design <strong id=\"selected-design-id\" data-value=\"" + std::to_string(s->design_id) + "\">" +
         std::to_string(s->design_id) + "</strong>";
  if (d.robust)
    out += ", judged over " + std::to_string(s->scenarios) +
           " scenarios; its series below are its run under scenario " +
           std::to_string(s->scenario.value_or(0)) + " (case " + std::to_string(s->case_id) + ")";
  out += ": the design on the Pareto front whose objectives over the baseline's have the least norm.</p>\n";

  out +=
      "<table "
      "id=\"selected-objectives\"><tr><th>objective</th><th>selected</th><th>baseline</th><th>change</th>";
  if (!s->low_pct.empty()) out += "<th>interval low</th><th>interval high</th>";
  out += "</tr>\n";
  for (std::size_t k = 0; k < d.objective_names.size() && k < s->objectives.size(); ++k) {
    out += "<tr data-objective=\"" + esc(d.objective_names[k]) + "\"><td>" + esc(objective_heading(d, k)) +
           "</td>" + cell(s->objectives[k]) + cell(k < s->reference.size() ? s->reference[k] : std::nan("")) +
           percent_cell(k < s->d_pct.size() ? s->d_pct[k] : std::nan(""));
    if (!s->low_pct.empty()) out += percent_cell(s->low_pct[k]) + percent_cell(s->high_pct[k]);
    out += "</tr>\n";
  }
  out += "</table>\n";

  out += "<table id=\"selected-variables\"><tr><th>variable</th><th>value</th></tr>\n";
  for (const auto& name : d.variable_names) {
    const auto it = s->design.find(name);
    out += "<tr data-variable=\"" + esc(name) + "\"><td>" + esc(name) + "</td>" +
           cell(it == s->design.end() ? std::nan("") : it->second) + "</tr>\n";
  }
  out += "</table>\n";

  out += "<h3>Its BNES, as the paper's Tables 1, 2 and A.1 list them</h3>\n";
  if (c.bnes.empty()) {
    out += "<p class=\"note\">" + esc(c.bnes_note.empty() ? "the design's deck has no BNES" : c.bnes_note) +
           "</p>\n";
    return;
  }
  out +=
      "<table id=\"bnes-table\"><tr><th>BNES</th><th>depth z (m)</th><th>EA<sub>i</sub> = k (N)</th>"
      "<th>d<sub>i</sub> = BA (N s)</th><th>&phi;<sub>0</sub> (deg)</th><th>mass (kg)</th><th>point</th>"
      "<th>chord type</th></tr>\n";
  for (std::size_t k = 0; k < c.bnes.size(); ++k) {
    const BnesRow& r = c.bnes[k];
    const std::string name = std::to_string(r.number) + (k == 0                   ? ". top"
                                                         : k + 1 == c.bnes.size() ? ". bottom"
                                                                                  : ". intermediate");
    out += "<tr data-point=\"" + std::to_string(r.point_id) + "\"><td>" + name + "</td>" +
           cell(r.depth_m, "depth") + scientific_cell(r.ea_n) + scientific_cell(r.ba_ns) +
           cell(r.phi0_deg, "phi0") + cell(r.mass_kg, "mass") + "<td>" + std::to_string(r.point_id) +
           "</td><td>" + esc(r.chords_differ ? "(differ)" : r.chord_type) + "</td></tr>\n";
  }
  out +=
      "</table>\n<p class=\"note\">phi<sub>0</sub> is the chords' angle to the rod's axis in the deck's "
      "geometry at t = 0 (the paper's y = L tan phi<sub>0</sub>); depth is the rod centre's z.</p>\n";
}

void reruns_section(std::string& out, const ReportContent& c) {
  out += "<h2 id=\"reruns\">The runs repeated for the time series</h2>\n";
  if (c.reruns.empty()) {
    out += "<p class=\"note\">None: the study has no baseline case to run.</p>\n";
    return;
  }
  out +=
      "<table id=\"reruns-table\"><tr><th>run</th><th>case</th><th>status</th><th>E_VIV (J)</th>"
      "<th>E_drag (J)</th><th>steps</th><th>dt (s)</th><th>wall (s)</th><th>equals its recorded "
      "result</th></tr>\n";
  for (const RerunEntry& e : c.reruns) {
    out += "<tr data-role=\"" + e.role + "\"><td>" + e.role + "</td><td>" + std::to_string(e.case_id) +
           "</td><td>" + esc(e.status == "error" ? "error: " + e.error : e.status) + "</td>" + cell(e.e_viv) +
           cell(e.e_drag) + "<td class=\"num\">" + std::to_string(e.steps) + "</td>" + cell(e.dt) +
           cell(e.wall_s) + "<td>" +
           (e.has_stored ? (e.matches_stored ? "yes, bit for bit" : "NO") : "no recorded result yet") +
           "</td></tr>\n";
  }
  out += "</table>\n";
}

}  // namespace

std::string html_page(const ReportContent& c) {
  const StudyDigest& d = *c.digest;
  const study::StudyDefinition& def = *c.definition;
  std::string out;
  out.reserve(1 << 16);
  out +=
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'; "
      "img-src 'self' data:\">\n<meta name=\"viewport\" content=\"width=device-width, "
      "initial-scale=1\">\n<link rel=\"icon\" href=\"data:,\">\n";
  out +=
      "<title>vivfarm report: " + esc(d.name) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  out += "<h1>Study " + esc(d.name) + "</h1>\n<p class=\"meta\">" + esc(c.db_path) + " &middot; " +
         (d.robust ? std::string(d.races ? "robust study with a race" : "robust study")
                   : std::string("plain study")) +
         " &middot; " + std::to_string(d.designs.size()) + " designs with results &middot; t_end " +
         results::csv::number(def.settings.t_end) + " s, scheme " + esc(def.settings.scheme) + " &middot; " +
         esc(c.generated_by) + "</p>\n";

  const storage::StateCounts& n = d.counts;
  out +=
      "<table "
      "id=\"counts\"><tr><th>cases</th><th>done</th><th>running</th><th>pending</th><th>failed</th></"
      "tr><tr><td>" +
      std::to_string(n.total()) + "</td><td id=\"count-done\">" + std::to_string(n.done) + "</td><td>" +
      std::to_string(n.leased) + "</td><td>" + std::to_string(n.pending) + "</td><td>" +
      std::to_string(n.failed) + "</td></tr></table>\n";
  if (!c.missing.empty()) {
    out += "<h2 id=\"missing\">Not shown yet</h2>\n<ul class=\"missing\">\n";
    for (const auto& m : c.missing) out += "<li>" + esc(m) + "</li>\n";
    out += "</ul>\n";
  }
  selected_section(out, c);
  reruns_section(out, c);

  std::string section;
  bool spectra_noted = c.spectra_note.empty();
  auto spectra_note = [&] {
    out += "<p class=\"note\" id=\"spectra-note\">" + esc(c.spectra_note) + "</p>\n";
    spectra_noted = true;
  };
  for (const FigureEntry& e : c.figures) {
    if (e.section != section) {
      section = e.section;
      // The spectra come after the power, as in the paper; without them their note stands there.
      if (section == "Design variables and objectives" && !spectra_noted) {
        out += "<h2>Wavelet spectra</h2>\n";
        spectra_note();
      }
      out += "<h2>" + esc(section) + "</h2>\n";
      if (section == "Wavelet spectra" && !spectra_noted) spectra_note();
    }
    out += "<figure id=\"figure-" + esc(e.figure.id) + "\">\n" + e.svg + "<figcaption>" + esc(e.caption) +
           " <a href=\"" + esc(e.png_file) + "\">PNG</a> <a href=\"" + esc(e.svg_file) +
           "\">SVG</a></figcaption>\n</figure>\n";
  }
  out += "</body>\n</html>\n";
  return out;
}

}  // namespace vivfarm::report
