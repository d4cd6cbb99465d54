#include "solver/integrate/scheme.hpp"

#include <array>
#include <utility>

#include "base/text.hpp"

namespace vivfarm::integrate {
namespace {

constexpr std::array<std::pair<Scheme, std::string_view>, 9> kNames{{
    {Scheme::Rk4, "rk4"},
    {Scheme::Rk2, "rk2"},
    {Scheme::Heun, "heun"},
    {Scheme::Euler, "euler"},
    {Scheme::Rk4c, "rk4c"},
    {Scheme::Lsrk54, "lsrk54"},
    {Scheme::Lsrk54Split, "lsrk54-split"},
    {Scheme::Lsrk54Damp, "lsrk54-damp"},
    {Scheme::Auto, "auto"},
}};

}  // namespace

std::optional<Scheme> parse_scheme(std::string_view name) {
  for (const auto& [scheme, text] : kNames)
    if (text::iequals(name, text)) return scheme;
  return std::nullopt;
}

std::string scheme_name(Scheme scheme) {
  for (const auto& [s, text] : kNames)
    if (s == scheme) return std::string(text);
  return "?";
}

bool is_known_scheme(const std::string& scheme) { return parse_scheme(scheme).has_value(); }

bool carries_viv_memory(Scheme scheme) {
  switch (scheme) {
    case Scheme::Rk4:
    case Scheme::Rk2:
    case Scheme::Heun:
    case Scheme::Euler:
      return false;
    case Scheme::Rk4c:
    case Scheme::Lsrk54:
    case Scheme::Lsrk54Split:
    case Scheme::Lsrk54Damp:
    case Scheme::Auto:
      return true;
  }
  return false;
}

}  // namespace vivfarm::integrate
