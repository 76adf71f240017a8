// Errors as values, for every PBI library.
//
// What comes from outside (a file, a sample, a command a person wrote) is checked and
// answered with Status or Expected<T>, never an exception and never an assert. An Error
// is one line that says where (file, line, field), what, which value, and what to do:
//   "deploy/models/gesture.hmm: line 12: state 3 has 0 mixtures; retrain with --mixtures 1 or more"
// Configuring throws base::ConfigError instead (base/error.hpp): a service that cannot
// start has nothing to answer.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace pbi::base {

class Error {
public:
    explicit Error(std::string message) : message_(std::move(message)) {}
    const std::string& message() const { return message_; }

private:
    std::string message_;
};

// A value or an Error. value() of an error (or error() of a value) is a programming bug
// and aborts via std::get.
template <class T>
class [[nodiscard]] Expected {
public:
    Expected(T value) : v_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
    Expected(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

    bool ok() const { return v_.index() == 0; }
    explicit operator bool() const { return ok(); }
    T& value() & { return std::get<0>(v_); }
    const T& value() const& { return std::get<0>(v_); }
    T&& value() && { return std::get<0>(std::move(v_)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    const Error& error() const { return std::get<1>(v_); }

private:
    std::variant<T, Error> v_;
};

// Success or an Error.
class [[nodiscard]] Status {
public:
    Status() = default;
    Status(Error error) : error_(std::move(error)) {}  // NOLINT(google-explicit-constructor)
    static Status Ok() { return {}; }

    bool ok() const { return !error_.has_value(); }
    explicit operator bool() const { return ok(); }
    const Error& error() const { return error_.value(); }

private:
    std::optional<Error> error_;
};

}  // namespace pbi::base
