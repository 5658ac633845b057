// Built as the libraries are (no GLM options; tests/CMakeLists.txt gives the
// aligned-types options to test_glm_aligned.cpp alone), linked into the same
// test binary: the layout the libraries read.
#include "glm_layout.h"

#ifdef GLM_FORCE_DEFAULT_ALIGNED_GENTYPES
#error "glm_layout_library.cpp must be built as the libraries are, without GLM_FORCE_DEFAULT_ALIGNED_GENTYPES"
#endif

namespace gregfold_test {

std::vector<LayoutEntry> library_layout() { return GF_LAYOUT_HERE(); }

} // namespace gregfold_test
