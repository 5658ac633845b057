// Internal to the core: running a loop's chunks through the host's job
// system (ParallelFor, gregfold/network.h) or, without one, in order on the
// calling thread.
#pragma once

#include <algorithm>
#include <cstddef>

#include "gregfold/network.h"

namespace gregfold::detail {

// How many chunks n items are cut into: at least `grain` items a chunk (a
// job system's dispatch costs microseconds, a chunk must outweigh it), at
// most `max_chunks` chunks (callers keep one result slot per chunk on the
// stack). Depends only on n, never on the threads, so a chunk's work and the
// order results are combined in are the same with or without a job system.
inline std::size_t chunk_count(std::size_t n, std::size_t grain, std::size_t max_chunks) {
    return std::clamp<std::size_t>((n + grain - 1) / grain, n > 0 ? 1 : 0, max_chunks);
}

// Items [begin, end) of chunk c of n items cut into `chunks`.
inline std::size_t chunk_begin(std::size_t n, std::size_t chunks, std::size_t c) { return n * c / chunks; }

// Calls fn(c) for every chunk c in [0, chunks): through parallel.run when
// there is one and more than one chunk, else directly. fn must be safe to
// call for different chunks at once.
template <class Fn>
void run_chunks(const ParallelFor& parallel, std::size_t chunks, Fn& fn) {
    if (parallel.run == nullptr || chunks < 2) {
        for (std::size_t c = 0; c < chunks; ++c) fn(c);
        return;
    }
    parallel.run(parallel.host, chunks, [](void* data, std::size_t c) { (*static_cast<Fn*>(data))(c); }, &fn);
}

} // namespace gregfold::detail
