// The one error type of pbi::robot: a value in the steady state, never an exception.
// The message is one line saying where, what, which value (and what to do).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace pbi::robot {

struct Error {
    std::string message;
};

// A T or the Error that prevented it.
template <class T>
class Expected {
public:
    Expected(T value) : v_(std::move(value)) {}  // NOLINT: implicit by design
    Expected(Error error) : v_(std::move(error)) {}  // NOLINT
    bool ok() const { return v_.index() == 0; }
    explicit operator bool() const { return ok(); }
    T& value() { return std::get<0>(v_); }
    const T& value() const { return std::get<0>(v_); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() { return value(); }
    const T& operator*() const { return value(); }
    const Error& error() const { return std::get<1>(v_); }

private:
    std::variant<T, Error> v_;
};

}  // namespace pbi::robot
