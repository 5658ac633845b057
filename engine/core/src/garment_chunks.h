// Internal to the core: how update_garment cuts its per-patch, per-group
// and per-edge loops into chunks for the host's threads (parallel.h). The
// counts depend only on the garment, so results are combined in the same
// order with or without a job system.
#pragma once

#include <cstddef>

#include "parallel.h"

namespace gregfold::detail {

// Items a chunk at least: a chunk must outweigh a job system's dispatch
// (microseconds); a patch's surface check or area is about 0.3-1 us.
inline constexpr std::size_t kGarmentPatchGrain = 512, kGarmentGroupGrain = 2048, kGarmentEdgeGrain = 2048;
inline constexpr std::size_t kGarmentMaxChunks = 64;

inline std::size_t garment_patch_chunks(std::size_t patches) {
    return chunk_count(patches, kGarmentPatchGrain, kGarmentMaxChunks);
}

} // namespace gregfold::detail
