// An RFC 4180 reader for checking exports, written apart from the exporter.
#pragma once

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace vivfarm::storage::testing {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;  // column name -> cell
};

inline CsvTable parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      record.push_back(cell);
      cell.clear();
    } else if (c == '\n') {
      record.push_back(cell);
      cell.clear();
      records.push_back(record);
      record.clear();
    } else {
      cell += c;
    }
  }
  CsvTable table;
  if (records.empty()) return table;
  table.header = records[0];
  for (std::size_t r = 1; r < records.size(); ++r) {
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < table.header.size() && k < records[r].size(); ++k) {
      row[table.header[k]] = records[r][k];
    }
    row["#fields"] = std::to_string(records[r].size());
    table.rows.push_back(row);
  }
  return table;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace vivfarm::storage::testing
