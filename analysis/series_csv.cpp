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
                                        const std::vector<std::string>& value_columns) {
  if (value_columns.empty()) return Error{file.string() + ": no value column asked for"};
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
  std::vector<std::size_t> v_cols;
  for (const auto& wanted : value_columns) {
    auto v_col = column(wanted, "value");
    if (!v_col) return v_col.error();
    v_cols.push_back(*v_col);
  }

  SeriesColumns out;
  out.names = value_columns;
  out.values.resize(value_columns.size());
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
    for (std::size_t c = 0; c < v_cols.size(); ++c) {
      const auto v = text::parse_real(fields[v_cols[c]]);
      if (!v)
        return text::expected_error(name, lines[i].number, "a finite number in column " + value_columns[c],
                                    fields[v_cols[c]]);
      out.values[c].push_back(*v);
    }
    out.time.push_back(*t);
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
  out.names = series.names;
  out.values.resize(series.values.size());
  for (std::size_t i = 0; i < series.time.size(); ++i) {
    if (series.time[i] < from || series.time[i] > to) continue;
    out.time.push_back(series.time[i]);
    for (std::size_t c = 0; c < series.values.size(); ++c) out.values[c].push_back(series.values[c][i]);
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
