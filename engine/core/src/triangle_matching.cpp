#include "triangle_matching.h"

#include <utility>

namespace gregfold::detail {
namespace {

// Edmonds' blossom algorithm for one free vertex at a time, on vertices
// 1..n (0 is the null vertex: match[v] == 0 means v is free).
class Blossoms {
public:
    Blossoms(std::size_t n, std::vector<int>& match)
        : match_(match), pre_(n + 1, 0), fa_(n + 1), col_(n + 1, 0), vis_(n + 1, 0), dead_(n + 1, false) {
        for (std::size_t i = 0; i <= n; ++i) fa_[i] = int(i);
    }

    // A new graph (more candidates): vertices dropped from the last one may
    // have augmenting paths again.
    void set_graph(const std::vector<std::vector<int>>* graph) {
        g_ = graph;
        std::fill(dead_.begin(), dead_.end(), false);
    }

    // Grows an alternating tree from the free vertex s; true when it found
    // an augmenting path (and flipped it). A tree that finds none is dropped
    // from the graph for good (Edmonds: no augmenting path of the rest goes
    // through it), so failed searches cost O(E) in all.
    bool augment(int s) {
        touched_.clear();
        queue_.clear();
        visit(s, 1);
        bool found = false;
        for (std::size_t head = 0; head < queue_.size() && !found; ++head) {
            const int x = queue_[head];
            for (int y : (*g_)[std::size_t(x)]) {
                if (dead_[std::size_t(y)] || find(x) == find(y) || col_[std::size_t(y)] == 2) continue;
                if (col_[std::size_t(y)] == 0) {
                    visit(y, 2);
                    pre_[std::size_t(y)] = x;
                    if (match_[std::size_t(y)] == 0) {
                        flip(y);
                        found = true;
                        break;
                    }
                    visit(match_[std::size_t(y)], 1);
                } else {
                    const int w = lca(x, y);
                    shrink(x, y, w);
                    shrink(y, x, w);
                }
            }
        }
        for (int v : touched_) {
            if (!found) dead_[std::size_t(v)] = true;
            fa_[std::size_t(v)] = v;
            col_[std::size_t(v)] = 0;
            pre_[std::size_t(v)] = 0;
        }
        return found;
    }

private:
    // Even vertices (colour 1) are queued to grow the tree from.
    void visit(int v, int colour) {
        if (col_[std::size_t(v)] == 0 && pre_[std::size_t(v)] == 0) touched_.push_back(v);
        col_[std::size_t(v)] = colour;
        if (colour == 1) queue_.push_back(v);
    }

    int find(int x) {
        int r = x;
        while (fa_[std::size_t(r)] != r) r = fa_[std::size_t(r)];
        while (fa_[std::size_t(x)] != r) x = std::exchange(fa_[std::size_t(x)], r);
        return r;
    }

    int lca(int x, int y) {
        ++stamp_;
        x = find(x);
        y = find(y);
        while (vis_[std::size_t(x)] != stamp_) {
            vis_[std::size_t(x)] = stamp_;
            x = find(pre_[std::size_t(match_[std::size_t(x)])]);
            if (y != 0) std::swap(x, y);
        }
        return x;
    }

    void shrink(int x, int y, int w) {
        while (find(x) != w) {
            pre_[std::size_t(x)] = y;
            y = match_[std::size_t(x)];
            if (col_[std::size_t(y)] == 2) visit(y, 1);
            if (find(x) == x) fa_[std::size_t(x)] = w;
            if (find(y) == y) fa_[std::size_t(y)] = w;
            x = pre_[std::size_t(y)];
        }
    }

    void flip(int u) {
        while (u != 0) {
            const int p = pre_[std::size_t(u)];
            const int last = match_[std::size_t(p)];
            match_[std::size_t(u)] = p;
            match_[std::size_t(p)] = u;
            u = last;
        }
    }

    std::vector<int>& match_;
    std::vector<int> pre_, fa_, col_, vis_;
    std::vector<bool> dead_;
    std::vector<int> queue_, touched_;
    const std::vector<std::vector<int>>* g_ = nullptr;
    int stamp_ = 0;
};

} // namespace

std::vector<std::int32_t> maximum_matching(std::size_t nodes, const std::vector<MatchCandidate>& candidates, int tiers) {
    std::vector<int> match(nodes + 1, 0);
    std::vector<std::vector<int>> graph(nodes + 1);
    Blossoms blossoms(nodes, match);
    for (int tier = 0; tier < tiers; ++tier) {
        for (const MatchCandidate& c : candidates) {
            if (c.tier != tier) continue;
            const int a = int(c.a) + 1, b = int(c.b) + 1;
            graph[std::size_t(a)].push_back(b);
            graph[std::size_t(b)].push_back(a);
            if (a != b && match[std::size_t(a)] == 0 && match[std::size_t(b)] == 0) {
                match[std::size_t(a)] = b;
                match[std::size_t(b)] = a;
            }
        }
        blossoms.set_graph(&graph);
        // A vertex with no augmenting path now has none after later
        // augmentations of the same graph either (Edmonds), so one try each.
        for (std::size_t v = 1; v <= nodes; ++v) {
            if (match[v] == 0 && !graph[v].empty()) blossoms.augment(int(v));
        }
    }
    // Each matched pair by its best candidate (candidates are best first).
    std::vector<std::int32_t> out(nodes, -1);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        const MatchCandidate& c = candidates[i];
        if (c.tier >= tiers || match[c.a + 1] != int(c.b) + 1 || out[c.a] >= 0) continue;
        out[c.a] = out[c.b] = std::int32_t(i);
    }
    return out;
}

} // namespace gregfold::detail
