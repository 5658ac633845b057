#include "gregfold/result.h"

namespace gregfold {

const char* to_string(ErrorCode code) {
    switch (code) {
    case ErrorCode::invalid_argument: return "invalid argument";
    case ErrorCode::non_finite: return "non-finite value";
    case ErrorCode::degenerate: return "degenerate geometry";
    case ErrorCode::not_watertight: return "not watertight";
    case ErrorCode::io: return "i/o error";
    case ErrorCode::parse: return "parse error";
    case ErrorCode::unsupported: return "unsupported";
    case ErrorCode::graphics_api: return "graphics API error";
    }
    return "unknown error";
}

} // namespace gregfold
