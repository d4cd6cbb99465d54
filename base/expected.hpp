// Errors as values at the library edges: a function that can fail returns
// Expected<T>, holding either the value or an Error a user can act on.
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace vivfarm {

struct Error {
  std::string message;  // what, where (file:line, case id) and why, ready to print
  // The machine failed (a full or failing disk, no memory), not what the user gave: a
  // command exits 1 for it, not 2.
  bool io_failure = false;
};

template <class T>
class Expected {
 public:
  Expected(T value) : v_(std::move(value)) {}      // NOLINT: implicit by design
  Expected(Error error) : v_(std::move(error)) {}  // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<T>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const { return std::get<Error>(v_); }

 private:
  std::variant<T, Error> v_;
};

// For functions that return nothing but can fail.
struct Ok {};
using Status = Expected<Ok>;
inline Status ok_status() { return Ok{}; }

}  // namespace vivfarm
