#include "solver/deck/internal/deck_parse.hpp"

namespace vivfarm::deck {

Row::Row(const std::string& file, const text::NumberedLine& line)
    : file_(file), line_(line.number), text_(text::trim(line.text)), fields_(text::data_fields(line.text)) {}

Error Row::expected(std::string_view what, std::string_view got) const {
  return text::expected_error(file_, line_, what, got);
}

Error Row::expected_columns(std::string_view counts, std::string_view layout) const {
  return expected(std::string(counts) + " columns (" + std::string(layout) + "), " +
                      std::to_string(fields_.size()) + " in",
                  text_);
}

Expected<double> Row::real(std::size_t i, std::string_view what) const {
  if (const auto v = text::parse_real(fields_[i])) return *v;
  return expected(std::string(what) + " as a number", fields_[i]);
}

Expected<int> Row::integer(std::size_t i, std::string_view what) const {
  if (const auto v = text::parse_int(fields_[i])) return *v;
  return expected(std::string(what) + " as an integer", fields_[i]);
}

Expected<double> Row::non_negative(std::size_t i, std::string_view what) const {
  Expected<double> v = real(i, what);
  if (v && *v < 0) return expected(std::string(what) + " >= 0", fields_[i]);
  return v;
}

Expected<double> Row::positive(std::size_t i, std::string_view what) const {
  Expected<double> v = real(i, what);
  if (v && !(*v > 0)) return expected(std::string(what) + " > 0", fields_[i]);
  return v;
}

std::vector<Row> data_rows(const Section& section, const std::string& file) {
  std::vector<Row> rows;
  for (const text::NumberedLine& line : section.rows) {
    Row row(file, line);
    if (row.size() > 0) rows.push_back(std::move(row));  // comment-only rows carry nothing
  }
  return rows;
}

}  // namespace vivfarm::deck
