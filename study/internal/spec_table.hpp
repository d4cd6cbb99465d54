// Reading one TOML table of a study spec with the keys it may hold: typed
// values, defaults, and errors that name the file, the line and the key.
// Internal to spec_reader.cpp; a failure throws SpecError, which never leaves it.
#pragma once

#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "study/study_spec.hpp"

namespace vivfarm::study::spec_detail {

// Thrown by SpecTable, caught in parse_study_spec.
struct SpecError {
  std::string message;
};

// One TOML table of the spec, with the keys it may hold; reads typed values and
// names the file, line and key when something is wrong.
class SpecTable {
 public:
  SpecTable(const toml::table& table, std::string source, std::string context)
      : table_(table), source_(std::move(source)), context_(std::move(context)) {}

  int line() const { return static_cast<int>(table_.source().begin.line); }
  SpecLoc loc() const { return {source_, line()}; }

  int line_of(std::string_view key) const {
    const toml::node* node = table_.get(key);
    return node ? static_cast<int>(node->source().begin.line) : line();
  }

  [[noreturn]] void fail(std::string_view key, const std::string& why) const {
    std::ostringstream msg;
    msg << source_ << ":" << line_of(key) << ": " << context_;
    if (!key.empty()) msg << (context_.empty() ? "" : " ") << "key '" << key << "'";
    msg << ": " << why;
    throw SpecError{msg.str()};
  }

  bool has(std::string_view key) {
    allowed_.insert(std::string(key));
    return table_.contains(key);
  }

  std::string string(std::string_view key, const std::optional<std::string>& fallback = {}) {
    if (!has(key)) return require(key, fallback);
    auto v = table_.get(key)->value_exact<std::string>();
    if (!v) fail(key, "expected a string");
    return *v;
  }

  double number(std::string_view key, std::optional<double> fallback = {}) {
    if (!has(key)) return require(key, fallback);
    return as_number(*table_.get(key), key);
  }

  std::int64_t integer(std::string_view key, std::optional<std::int64_t> fallback = {}) {
    if (!has(key)) return require(key, fallback);
    auto v = table_.get(key)->value_exact<std::int64_t>();
    if (!v) fail(key, "expected an integer");
    return *v;
  }

  bool boolean(std::string_view key, bool fallback) {
    if (!has(key)) return fallback;
    auto v = table_.get(key)->value_exact<bool>();
    if (!v) fail(key, "expected true or false");
    return *v;
  }

  std::vector<double> numbers(std::string_view key, std::size_t count, std::vector<double> fallback) {
    if (!has(key)) return fallback;
    const toml::array* array = table_.get(key)->as_array();
    if (!array || array->size() != count) {
      fail(key, "expected an array of " + std::to_string(count) + " numbers");
    }
    return numbers_of(*array, key);
  }

  // An array of at least `min_count` numbers, of any length above.
  std::vector<double> number_list(std::string_view key, std::size_t min_count, std::vector<double> fallback) {
    if (!has(key)) return fallback;
    const toml::array* array = table_.get(key)->as_array();
    if (!array || array->size() < min_count) {
      fail(key, "expected an array of at least " + std::to_string(min_count) + " number" +
                    (min_count == 1 ? "" : "s"));
    }
    return numbers_of(*array, key);
  }

  std::vector<double> numbers_of(const toml::array& array, std::string_view key) {
    std::vector<double> out;
    for (const toml::node& node : array) out.push_back(as_number(node, key));
    return out;
  }

  const toml::table* subtable(std::string_view key) {
    if (!has(key)) return nullptr;
    const toml::table* sub = table_.get(key)->as_table();
    if (!sub) fail(key, "expected a table");
    return sub;
  }

  const toml::array* array(std::string_view key) {
    if (!has(key)) return nullptr;
    const toml::array* arr = table_.get(key)->as_array();
    if (!arr) fail(key, "expected an array");
    return arr;
  }

  // Every key must have been asked for: a misspelt key is an error, not a silent default.
  void reject_unknown_keys() const {
    for (auto&& [key, node] : table_) {
      if (!allowed_.count(std::string(key.str()))) {
        std::ostringstream msg;
        msg << source_ << ":" << key.source().begin.line << ": " << context_ << (context_.empty() ? "" : " ")
            << "unknown key '" << key.str() << "'";
        throw SpecError{msg.str()};
      }
    }
  }

 private:
  template <class T>
  T require(std::string_view key, const std::optional<T>& fallback) const {
    if (!fallback) fail(key, "missing (required)");
    return *fallback;
  }

  double as_number(const toml::node& node, std::string_view key) const {
    if (auto d = node.value_exact<double>()) {
      if (!std::isfinite(*d)) fail(key, "expected a finite number");
      return *d;
    }
    if (auto i = node.value_exact<std::int64_t>()) return static_cast<double>(*i);
    fail(key, "expected a number");
  }

  const toml::table& table_;
  std::string source_;
  std::string context_;
  std::set<std::string> allowed_;
};

}  // namespace vivfarm::study::spec_detail
