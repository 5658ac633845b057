#include "gregfold/skinning.h"

#include <algorithm>
#include <string>

#include "skinning_detail.h"

namespace gregfold {

namespace detail {

void skin_patches_linear(const Patch* rest, const PointSkin* skin, const glm::mat4* joints, Patch* out, std::size_t first,
                         std::size_t last) {
    for (std::size_t p = first; p < last; ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            const PointSkin& s = skin[p * kPatchPoints + std::size_t(k)];
            const glm::vec4 q(rest[p].points[std::size_t(k)], 1.0f);
            glm::vec4 r(0.0f);
            float total = 0.0f;
            for (int j = 0; j < 4; ++j) {
                if (s.weights[j] == 0.0f) continue;
                r += s.weights[j] * (joints[s.joints[j]] * q);
                total += s.weights[j];
            }
            out[p].points[std::size_t(k)] = total > 0.0f ? glm::vec3(r) / total : glm::vec3(q);
        }
    }
}

} // namespace detail

void SkinBlend::add(std::uint32_t joint, float weight) {
    if (weight == 0.0f) return;
    for (int i = 0; i < n; ++i) {
        if (w[std::size_t(i)].first == joint) {
            w[std::size_t(i)].second += weight;
            return;
        }
    }
    if (n < int(w.size())) w[std::size_t(n++)] = {joint, weight};
}

void SkinBlend::add(const SkinBlend& other, float scale) {
    for (int i = 0; i < other.n; ++i) add(other.w[std::size_t(i)].first, scale * other.w[std::size_t(i)].second);
}

PointSkin SkinBlend::top4() const {
    std::array<std::pair<std::uint32_t, float>, 16> s = w;
    std::sort(s.begin(), s.begin() + n, [](const auto& a, const auto& b) { return a.second > b.second; });
    PointSkin out;
    float total = 0.0f;
    const int k = std::min(n, 4);
    for (int i = 0; i < k; ++i) total += std::max(s[std::size_t(i)].second, 0.0f);
    for (int i = 0; i < k && total > 0.0f; ++i) {
        out.joints[i] = s[std::size_t(i)].first;
        out.weights[i] = std::max(s[std::size_t(i)].second, 0.0f) / total;
    }
    return out;
}

Status skin_points(std::span<const Patch> rest, std::span<const PointSkin> skin, std::span<const glm::mat4> joints,
                   std::span<Patch> out) {
    if (rest.size() != out.size() || skin.size() != rest.size() * kPatchPoints) {
        return Error{ErrorCode::invalid_argument, "skin_points: " + std::to_string(rest.size()) + " rest patches, " +
                                                      std::to_string(out.size()) + " out, " + std::to_string(skin.size()) +
                                                      " point skins (20 a patch needed)"};
    }
    for (std::size_t i = 0; i < skin.size(); ++i) {
        for (int k = 0; k < 4; ++k) {
            if (skin[i].weights[k] != 0.0f && skin[i].joints[k] >= joints.size()) {
                return Error{ErrorCode::invalid_argument, "skin_points: point " + std::to_string(i) + " names joint " +
                                                              std::to_string(skin[i].joints[k]) + " of " +
                                                              std::to_string(joints.size())};
            }
        }
    }
    detail::skin_patches_linear(rest.data(), skin.data(), joints.data(), out.data(), 0, rest.size());
    return {};
}

} // namespace gregfold
