#include "analysis/series_csv.hpp"

#include <string_view>

#include "base/text.hpp"
#include "base/text_file.hpp"

namespace vivfarm::analysis {

namespace {

std::vector<std::string> split_commas(std::string_view row) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = row.find(',', begin);
    fields.push_back(
        text::trim(row.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin)));
    if (end == std::string_view::npos) return fields;
    begin = end + 1;
  }
}

}  // namespace

Expected<SeriesColumns> read_series_csv(const std::filesystem::path& file, const std::string& time_column,
                                        const std::string& value_column) {
  auto bytes = read_text_file(file, "time-series CSV");
  if (!bytes) return bytes.error();
  const std::string name = file.string();
  const std::vector<text::NumberedLine> lines = text::split_lines(*bytes);
  std::size_t first = 0;
  while (first < lines.size() && text::is_blank(lines[first].text)) ++first;
  if (first == lines.size()) return Error{name + ": empty file, expected a header row of column names"};
  const std::vector<std::string> header = split_commas(lines[first].text);
  auto column = [&](const std::string& wanted, const char* role) -> Expected<std::size_t> {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == wanted) return i;
    std::string names;
    for (const auto& h : header) names += (names.empty() ? "" : ", ") + h;
    return Error{
        text::located(name, lines[first].number,
                      "no " + std::string(role) + " column '" + wanted + "' (columns: " + names + ")")};
  };
  auto t_col = column(time_column, "time");
  if (!t_col) return t_col.error();
  auto v_col = column(value_column, "value");
  if (!v_col) return v_col.error();

  SeriesColumns out;
  for (std::size_t i = first + 1; i < lines.size(); ++i) {
    if (text::is_blank(lines[i].text)) continue;
    const std::vector<std::string> fields = split_commas(lines[i].text);
    if (fields.size() != header.size())
      return Error{text::located(
          name, lines[i].number,
          std::to_string(fields.size()) + " fields, the header has " + std::to_string(header.size()))};
    const auto t = text::parse_real(fields[*t_col]);
    if (!t)
      return text::expected_error(name, lines[i].number, "a finite number in column " + time_column,
                                  fields[*t_col]);
    const auto v = text::parse_real(fields[*v_col]);
    if (!v)
      return text::expected_error(name, lines[i].number, "a finite number in column " + value_column,
                                  fields[*v_col]);
    out.time.push_back(*t);
    out.values.push_back(*v);
    out.lines.push_back(lines[i].number);
  }
  if (out.time.empty()) return Error{name + ": a header and no rows"};
  return out;
}

Expected<SeriesColumns> window_of(const SeriesColumns& series, double from, double to, std::size_t min_rows) {
  using text::format_real;
  if (!(from < to))
    return Error{"window " + format_real(from) + "," + format_real(to) +
                 ": the start must come before the end"};
  SeriesColumns out;
  for (std::size_t i = 0; i < series.time.size(); ++i) {
    if (series.time[i] < from || series.time[i] > to) continue;
    out.time.push_back(series.time[i]);
    out.values.push_back(series.values[i]);
    out.lines.push_back(series.lines[i]);
  }
  if (out.time.size() < min_rows)
    return Error{"window " + format_real(from) + "," + format_real(to) + " s holds " +
                 std::to_string(out.time.size()) + (out.time.size() == 1 ? " row" : " rows") + ", at least " +
                 std::to_string(min_rows) + " are needed (the series runs from t = " +
                 format_real(series.time.front()) + " to " + format_real(series.time.back()) + " s)"};
  return out;
}

}  // namespace vivfarm::analysis
