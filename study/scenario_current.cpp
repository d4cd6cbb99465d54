#include "study/scenario_current.hpp"

#include <algorithm>
#include <vector>

#include "base/text.hpp"
#include "solver/current/current_reader.hpp"

namespace vivfarm::study {
namespace {

struct Table {
  std::vector<std::string> header;        // the lines before the data rows, as read
  std::vector<std::vector<double>> rows;  // the data rows' numbers
};

// The file split as MoorDyn reads it: `header_lines` lines, then rows of numbers (blank
// lines skipped). The reader has already accepted the text.
Table split(std::string_view text, std::size_t header_lines) {
  Table t;
  const std::vector<text::NumberedLine> lines = text::split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (i < header_lines) {
      t.header.push_back(lines[i].text);
      continue;
    }
    if (text::is_blank(lines[i].text)) continue;
    std::vector<double> row;
    for (const std::string& f : text::raw_fields(lines[i].text)) row.push_back(*text::parse_real(f));
    t.rows.push_back(std::move(row));
  }
  return t;
}

double shear_factor(double z, double z_bottom, double z_top, double shear) {
  if (!(z_top > z_bottom)) return 1.0;
  const double z_mid = 0.5 * (z_bottom + z_top);
  return 1.0 + shear * (z - z_mid) / (z_top - z_bottom);
}

std::string join(const std::vector<double>& row) {
  std::string line;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i > 0) line += ' ';
    line += text::format_real(row[i]);
  }
  return line;
}

// Column c of the rows at time tq: linear between the rows around it, clamped to the first
// and last rows (column 0 holds the times).
double at_time(const std::vector<std::vector<double>>& rows, std::size_t c, double tq) {
  if (tq <= rows.front()[0]) return rows.front()[c];
  if (tq >= rows.back()[0]) return rows.back()[c];
  std::size_t b = 1;
  while (rows[b][0] < tq) ++b;
  const std::vector<double>& ra = rows[b - 1];
  const std::vector<double>& rb = rows[b];
  const double w = (tq - ra[0]) / (rb[0] - ra[0]);
  return ra[c] + w * (rb[c] - ra[c]);
}

}  // namespace

Expected<std::string> perturbed_current(std::string_view text, int kind, const std::string& name,
                                        const CurrentPerturbation& p, const std::string& note) {
  auto field = current::read_current_text(text, kind, name);
  if (!field) return field.error();
  if (p.identity()) return std::string(text);
  if (kind == 1 && p.time_shift != 0.0)
    return Error{name + ": a time shift needs a dynamic current (Currents 2); this one is a steady profile"};

  std::string out;
  const auto header_out = [&](const std::vector<std::string>& header) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      out += header[i];
      if (i == 0 && !note.empty()) out += " [" + note + "]";
      out += '\n';
    }
  };
  if (kind == 1) {
    Table t = split(text, 3);
    double z_bottom = t.rows.front()[0], z_top = z_bottom;
    for (const auto& r : t.rows) {
      z_bottom = std::min(z_bottom, r[0]);
      z_top = std::max(z_top, r[0]);
    }
    header_out(t.header);
    for (auto& r : t.rows) {
      const double factor = p.scale * shear_factor(r[0], z_bottom, z_top, p.shear);
      for (std::size_t c = 1; c < r.size(); ++c) r[c] = r[c] * factor;
      out += join(r) + "\n";
    }
    return out;
  }
  Table t = split(text, 6);
  const std::vector<double>& z = field->z_levels();
  const double z_bottom = z.front(), z_top = z.back();  // the reader checked they ascend
  header_out(t.header);
  const std::size_t nz = z.size();
  for (const auto& r : t.rows) {
    std::vector<double> row{r[0]};
    for (std::size_t c = 1; c < r.size(); ++c) {
      const std::size_t iz = (c - 1) % nz;
      const double factor = p.scale * shear_factor(z[iz], z_bottom, z_top, p.shear);
      const double v = p.time_shift == 0.0 ? r[c] : at_time(t.rows, c, r[0] - p.time_shift);
      row.push_back(v * factor);
    }
    out += join(row) + "\n";
  }
  return out;
}

}  // namespace vivfarm::study
