// gregfold/result.h: how fallible functions report failure.
//
// Functions that can fail on user input return Result<T>: either the value or
// an Error whose message names the problem (file, patch index, edge, ...).
// Nothing in gregfold aborts or throws on bad input.
#pragma once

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

const char* to_string(ErrorCode code);

struct Error {
    ErrorCode code;
    std::string message;
    int api_result = 0; // with ErrorCode::graphics_api: the API's result code (a VkResult)
};

// A value or an Error. Check ok() (or operator bool) before value().
// [[nodiscard]]: a dropped Result is a dropped error.
template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : state_(std::move(value)) {}
    Result(Error error) : state_(std::move(error)) {}

    bool ok() const { return state_.index() == 0; }
    explicit operator bool() const { return ok(); }

    T& value() & { return std::get<0>(state_); }
    const T& value() const& { return std::get<0>(state_); }
    T&& value() && { return std::get<0>(std::move(state_)); }
    const Error& error() const { return std::get<1>(state_); }

private:
    std::variant<T, Error> state_;
};

// Result<void>: success carries no value.
template <>
class [[nodiscard]] Result<void> {
public:
    Result() = default;
    Result(Error error) : error_(std::move(error)), ok_(false) {}

    bool ok() const { return ok_; }
    explicit operator bool() const { return ok_; }
    const Error& error() const { return error_; }

private:
    Error error_{ErrorCode::invalid_argument, {}};
    bool ok_ = true;
};

using Status = Result<void>;

} // namespace gregfold
