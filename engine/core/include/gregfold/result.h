// gregfold/result.h: how fallible functions report failure.
//
// Functions that can fail on user input return Result<T>: either the value or
// an Error whose message names the problem (file, patch index, edge, ...).
// Nothing in gregfold aborts or throws on bad input.
//
// The accessors' contract: value() needs ok(), error() needs !ok(). Breaking
// it is a bug in the caller, not bad input: the program stops (std::abort)
// after printing which accessor was misused and, for value(), the error's
// code and message to stderr, in every build type; it never throws (no
// std::bad_variant_access). Where an error is an expected outcome, ask
// first, or use the checked accessors value_if() (null on an error) and
// value_or(fallback). Copies of a Result are independent; one Result is not
// to be read and written from two threads at once.
#pragma once

#include "gregfold/core_export.h"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <variant>

namespace gregfold {

enum class ErrorCode {
    invalid_argument, // sizes, indices or enum values out of range
    non_finite,       // NaN or infinite coordinates
    degenerate,       // geometry with no defined tangent plane (collapsed edge, parallel tangents)
    not_watertight,   // two patches said to share an edge do not share its points
    io,               // a file could not be opened, read or written
    parse,            // a file's contents do not follow the documented format
    unsupported,      // the device lacks a feature or limit the call needs
    graphics_api,     // a graphics API call failed (its result code is in Error::api_result)
};

GREGFOLD_CORE_API const char* to_string(ErrorCode code);

struct Error {
    ErrorCode code;
    std::string message;
    int api_result = 0; // with ErrorCode::graphics_api: the API's result code (a VkResult)
};

namespace detail {
// The contract's stop (see the top of this file): out of line from the
// accessors, so their checked path stays one compare and branch.
[[noreturn]] inline void misused_result(const char* accessor, const Error* error) noexcept {
    if (error) {
        std::fprintf(stderr, "gregfold: Result::%s() called on an error (%s): %s\n", accessor, to_string(error->code),
                     error->message.c_str());
    } else {
        std::fprintf(stderr, "gregfold: Result::%s() called on a Result that holds a value\n", accessor);
    }
    std::abort();
}
} // namespace detail

// A value or an Error. Check ok() (or operator bool) before value().
// [[nodiscard]]: a dropped Result is a dropped error.
template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : state_(std::move(value)) {}
    Result(Error error) : state_(std::move(error)) {}

    bool ok() const noexcept { return state_.index() == 0; }
    explicit operator bool() const noexcept { return ok(); }

    // Precondition ok(); on an error the program stops (see above).
    T& value() & noexcept { return *checked_value(*this); }
    const T& value() const& noexcept { return *checked_value(*this); }
    T&& value() && noexcept { return std::move(*checked_value(*this)); }
    // Precondition !ok(); on a value the program stops (see above).
    const Error& error() const noexcept {
        const Error* e = std::get_if<1>(&state_);
        if (!e) detail::misused_result("error", nullptr);
        return *e;
    }

    // The checked accessors: the value, or null / `fallback` on an error.
    T* value_if() noexcept { return std::get_if<0>(&state_); }
    const T* value_if() const noexcept { return std::get_if<0>(&state_); }
    template <class U>
    T value_or(U&& fallback) const& {
        const T* v = value_if();
        return v ? *v : static_cast<T>(std::forward<U>(fallback));
    }
    template <class U>
    T value_or(U&& fallback) && {
        T* v = value_if();
        return v ? std::move(*v) : static_cast<T>(std::forward<U>(fallback));
    }

private:
    template <class Self>
    static auto* checked_value(Self& self) noexcept {
        auto* v = std::get_if<0>(&self.state_);
        if (!v) detail::misused_result("value", std::get_if<1>(&self.state_));
        return v;
    }

    std::variant<T, Error> state_;
};

// Result<void>: success carries no value.
template <>
class [[nodiscard]] Result<void> {
public:
    Result() = default;
    Result(Error error) : error_(std::move(error)), ok_(false) {}

    bool ok() const noexcept { return ok_; }
    explicit operator bool() const noexcept { return ok_; }
    // Precondition !ok(); on success the program stops (see the top of this file).
    const Error& error() const noexcept {
        if (ok_) detail::misused_result("error", nullptr);
        return error_;
    }

private:
    Error error_{ErrorCode::invalid_argument, {}};
    bool ok_ = true;
};

using Status = Result<void>;

} // namespace gregfold
