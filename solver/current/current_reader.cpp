#include "solver/current/current_reader.hpp"

#include <optional>
#include <vector>

#include "base/text.hpp"
#include "base/text_file.hpp"

namespace vivfarm::current {
namespace {

// Rows of a dynamic file run to ~80 numbers; messages quote their start.
std::string excerpt(std::string_view row) {
  const std::string t = text::trim(row);
  return t.size() <= 60 ? t : t.substr(0, 57) + "...";
}

struct NumberRow {
  int line = 0;
  std::string text;
  std::vector<double> values;
};

// Every non-blank line from index `first` on, as numbers.
Expected<std::vector<NumberRow>> number_rows(const std::vector<text::NumberedLine>& lines, std::size_t first,
                                             const std::string& name, std::string_view what) {
  std::vector<NumberRow> rows;
  for (std::size_t i = first; i < lines.size(); ++i) {
    if (text::is_blank(lines[i].text)) continue;
    NumberRow row{lines[i].number, lines[i].text, {}};
    for (const std::string& f : text::raw_fields(lines[i].text)) {
      const auto v = text::parse_real(f);
      if (!v) return text::expected_error(name, row.line, std::string(what) + " as numbers", f);
      row.values.push_back(*v);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

Status check_ascending(const std::vector<double>& xs, const std::vector<int>& lines,
                       const std::vector<std::string>& tokens, const std::string& name,
                       std::string_view what) {
  for (std::size_t i = 1; i < xs.size(); ++i)
    if (!(xs[i] > xs[i - 1]))
      return text::expected_error(
          name, lines[i],
          std::string(what) + " strictly ascending (after " + text::format_real(xs[i - 1]) + ")", tokens[i]);
  return ok_status();
}

Expected<CurrentField> read_steady(const std::vector<text::NumberedLine>& lines, const std::string& name) {
  Expected<std::vector<NumberRow>> rows = number_rows(lines, 3, name, "a profile row 'z ux [uy [uz]]'");
  if (!rows) return rows.error();
  if (rows->empty())
    return text::expected_error(name, static_cast<int>(lines.size()),
                                "profile rows 'z ux [uy [uz]]' after the 3 header lines", "none");
  const std::size_t width = rows->front().values.size();
  std::vector<double> z;
  std::vector<Vec3> u;
  std::vector<int> at;
  std::vector<std::string> tokens;
  for (const NumberRow& r : *rows) {
    const std::size_t n = r.values.size();
    if (n < 2 || n > 4)
      return text::expected_error(name, r.line, "2 to 4 values 'z ux [uy [uz]]'", excerpt(r.text));
    if (n != width)
      return text::expected_error(name, r.line,
                                  std::to_string(width) + " values, as in the first row (line " +
                                      std::to_string(rows->front().line) + ")",
                                  excerpt(r.text));
    z.push_back(r.values[0]);
    u.push_back({r.values[1], n > 2 ? r.values[2] : 0.0, n > 3 ? r.values[3] : 0.0});
    at.push_back(r.line);
    tokens.push_back(text::raw_fields(r.text)[0]);
  }
  if (Status s = check_ascending(z, at, tokens, name, "z levels"); !s) return s.error();
  return CurrentField::steady(std::move(z), std::move(u));
}

Expected<CurrentField> read_dynamic(const std::vector<text::NumberedLine>& lines, const std::string& name) {
  if (lines.size() < 5 || text::is_blank(lines[4].text))
    return text::expected_error(name, 5, "the z levels (m) on line 5", lines.size() < 5 ? "end of file" : "");
  std::vector<double> z;
  const std::vector<std::string> z_tokens = text::raw_fields(lines[4].text);
  for (const std::string& f : z_tokens) {
    const auto v = text::parse_real(f);
    if (!v) return text::expected_error(name, 5, "the z levels (m) as numbers", f);
    z.push_back(*v);
  }
  if (Status s = check_ascending(z, std::vector<int>(z.size(), 5), z_tokens, name, "z levels"); !s)
    return s.error();
  Expected<std::vector<NumberRow>> rows =
      number_rows(lines, 6, name, "a time row 't ux(z1..zn) [uy(..) [uz(..)]]'");
  if (!rows) return rows.error();
  if (rows->empty())
    return text::expected_error(name, static_cast<int>(lines.size()),
                                "time rows 't ux(z1..zn) ...' from line 7 on", "none");
  const std::size_t nz = z.size();
  const std::size_t width = rows->front().values.size();
  std::vector<double> t;
  std::vector<int> at;
  std::vector<std::string> tokens;
  std::vector<Vec3> u;
  for (const NumberRow& r : *rows) {
    const std::size_t n = r.values.size();
    if (n != 1 + nz && n != 1 + 2 * nz && n != 1 + 3 * nz)
      return text::expected_error(name, r.line,
                                  "1 + " + std::to_string(nz) + ", 1 + " + std::to_string(2 * nz) +
                                      " or 1 + " + std::to_string(3 * nz) +
                                      " values (t, then ux, uy, uz at the " + std::to_string(nz) +
                                      " z levels), " + std::to_string(n) + " in",
                                  excerpt(r.text));
    if (n != width)
      return text::expected_error(name, r.line,
                                  std::to_string(width) + " values, as in the first row (line " +
                                      std::to_string(rows->front().line) + "), " + std::to_string(n) + " in",
                                  excerpt(r.text));
    t.push_back(r.values[0]);
    at.push_back(r.line);
    tokens.push_back(text::raw_fields(r.text)[0]);
    const std::size_t comps = (n - 1) / nz;
    for (std::size_t iz = 0; iz < nz; ++iz) {
      Vec3 v{0, 0, 0};
      for (std::size_t c = 0; c < comps; ++c) v[c] = r.values[1 + c * nz + iz];
      u.push_back(v);
    }
  }
  if (Status s = check_ascending(t, at, tokens, name, "times"); !s) return s.error();
  return CurrentField::dynamic(std::move(z), std::move(t), std::move(u));
}

}  // namespace

Expected<CurrentField> read_current_text(std::string_view content, int kind, const std::string& name) {
  const std::vector<text::NumberedLine> lines = text::split_lines(content);
  if (kind == 1) return read_steady(lines, name);
  if (kind == 2) return read_dynamic(lines, name);
  return Error{name +
               ": expected a current file kind of 1 (steady profile) or 2 (dynamic "
               "profile), got " +
               std::to_string(kind)};
}

Expected<CurrentField> read_current_file(const std::filesystem::path& path, int kind) {
  Expected<std::string> content =
      read_text_file(path, kind == 2 ? "dynamic current profile" : "current profile");
  if (!content) return content.error();
  return read_current_text(*content, kind, path.string());
}

std::filesystem::path default_current_path(const deck::Deck& deck) {
  const int kind = deck.options.Currents;
  if (kind != 1 && kind != 2) return {};
  return deck.path.parent_path() / (kind == 1 ? "current_profile.txt" : "current_profile_dynamic.txt");
}

Expected<CurrentField> read_deck_current(const deck::Deck& deck, const std::filesystem::path& file) {
  if (deck.options.Currents == 0) return CurrentField{};
  return read_current_file(file.empty() ? default_current_path(deck) : file, deck.options.Currents);
}

}  // namespace vivfarm::current
