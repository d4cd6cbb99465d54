#include "study/derived_fields.hpp"

#include <muParser.h>

#include <cmath>
#include <sstream>

namespace vivfarm::study {

struct DerivedEvaluator::Impl {
  std::vector<DerivedField> fields;
  std::vector<std::string> names;
  // One slot per variable; the parsers hold pointers into it, so it never resizes.
  std::vector<double> slots;
  std::vector<mu::Parser> parsers;  // one per field
};

DerivedEvaluator::DerivedEvaluator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DerivedEvaluator::DerivedEvaluator(DerivedEvaluator&&) noexcept = default;
DerivedEvaluator& DerivedEvaluator::operator=(DerivedEvaluator&&) noexcept = default;
DerivedEvaluator::~DerivedEvaluator() = default;

namespace {

// Why `expr` is not a plain expression of one value: an assignment ('=' that is not part of
// '==', '<=', '>=' or '!='); "" when it is none.
std::string not_one_value(const std::string& expr) {
  for (std::size_t i = 0; i < expr.size(); ++i) {
    if (expr[i] != '=') continue;
    const char before = i > 0 ? expr[i - 1] : ' ';
    const char after = i + 1 < expr.size() ? expr[i + 1] : ' ';
    if (after == '=') {
      ++i;  // '=='
      continue;
    }
    if (before == '<' || before == '>' || before == '!') continue;
    return "expected an expression of the variables, got an assignment (a design variable is not set here)";
  }
  return "";
}

}  // namespace

Expected<DerivedEvaluator> DerivedEvaluator::compile(const std::vector<DerivedField>& fields,
                                                     const std::vector<std::string>& variable_names) {
  auto impl = std::make_unique<Impl>();
  impl->fields = fields;
  impl->names = variable_names;
  impl->slots.assign(variable_names.size(), 0.0);
  impl->parsers.resize(fields.size());
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const DerivedField& field = fields[f];
    mu::Parser& parser = impl->parsers[f];
    try {
      for (std::size_t v = 0; v < variable_names.size(); ++v) {
        parser.DefineVar(variable_names[v], &impl->slots[v]);
      }
      // An expression computes one value from the variables: muParser's assignments (=, +=, ...)
      // would change a design variable for the fields after it, and a comma list keeps only
      // its last value.
      if (const std::string why = not_one_value(field.expr); !why.empty())
        return Error{field.loc.where() + ": [[derived]] target '" + field.target + "': expr '" + field.expr +
                     "': " + why};
      parser.SetExpr(field.expr);
      // Parses now, so that a bad expression or an unknown name is a spec error.
      (void)parser.Eval();
      if (parser.GetNumResults() != 1)
        return Error{field.loc.where() + ": [[derived]] target '" + field.target + "': expr '" + field.expr +
                     "': expected one value, got a list of " + std::to_string(parser.GetNumResults())};
    } catch (const mu::Parser::exception_type& e) {
      std::string names;
      for (const auto& name : variable_names) names += (names.empty() ? "" : ", ") + name;
      return Error{field.loc.where() + ": [[derived]] target '" + field.target + "': expr '" + field.expr +
                   "': " + e.GetMsg() + " (variables: " + names + ")"};
    }
  }
  return DerivedEvaluator(std::move(impl));
}

Expected<std::vector<double>> DerivedEvaluator::evaluate(const std::map<std::string, double>& design) {
  for (std::size_t v = 0; v < impl_->names.size(); ++v) {
    auto it = design.find(impl_->names[v]);
    if (it == design.end()) {
      return Error{"derived fields: design has no value for variable '" + impl_->names[v] + "'"};
    }
    impl_->slots[v] = it->second;
  }
  std::vector<double> values;
  values.reserve(impl_->fields.size());
  for (std::size_t f = 0; f < impl_->fields.size(); ++f) {
    const DerivedField& field = impl_->fields[f];
    double value = 0;
    try {
      value = impl_->parsers[f].Eval();
    } catch (const mu::Parser::exception_type& e) {
      return Error{field.loc.where() + ": [[derived]] target '" + field.target + "': " + e.GetMsg()};
    }
    if (!std::isfinite(value)) {
      std::ostringstream msg;
      msg.precision(17);
      msg << field.loc.where() << ": [[derived]] target '" << field.target << "': expr '" << field.expr
          << "' is not finite (" << value << ") for the design {";
      const char* sep = "";
      for (const auto& [name, x] : design) {
        msg << sep << name << " = " << x;
        sep = ", ";
      }
      msg << "}";
      return Error{msg.str()};
    }
    values.push_back(value);
  }
  return values;
}

}  // namespace vivfarm::study
