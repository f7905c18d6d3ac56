// The texel cache's tag array: set-associative, LRU, allocate on miss at tag-check time
// (Igehy 1998: tags are checked ahead of the data, so a line already requested counts as a
// hit and its data arrives with the outstanding miss). Each line remembers the cycle its data
// arrives. Sets = size / (line_bytes · ways); set index = line number mod sets.
#pragma once

#include <cstdint>
#include <vector>

namespace texsim::timing {

class TexelCache {
public:
    // Throws InputError if the cache holds fewer lines than ways (no complete set).
    TexelCache(std::int64_t size_bytes, int ways, int line_bytes);

    struct Probe {
        bool hit = false;
        std::uint64_t ready = 0; // cycle the line's data is (or will be) in the cache
    };
    // Looks `line` up without changing anything.
    Probe probe(std::uint64_t line) const;
    // On a hit: access(line, ·) (LRU updated, the hit counted) and true with the line's
    // ready cycle in `ready`; on a miss: nothing changes (as probe), false.
    bool access_if_hit(std::uint64_t line, std::uint64_t& ready) {
        Way* base = &ways_array_[set_of(line) * std::size_t(ways_)];
        for (int w = 0; w < ways_; ++w) {
            Way& way = base[w];
            if (way.valid && way.line == line) {
                way.last_use = ++stamp_;
                ++hits_;
                ready = way.ready;
                return true;
            }
        }
        return false;
    }
    // Looks `line` up and updates LRU; on a miss allocates it (evicting the least recently
    // used way of its set) with its data arriving at `fill_ready`.
    Probe access(std::uint64_t line, std::uint64_t fill_ready);
    // Installs `line` as present (data ready at cycle 0), most recently used, without
    // counting a hit or a miss: a warm cache.
    void warm(std::uint64_t line);

    std::uint64_t hits() const { return hits_; }
    std::uint64_t misses() const { return misses_; }
    int sets() const { return sets_; }
    int ways() const { return ways_; }

private:
    std::size_t set_of(std::uint64_t line) const {
        return std::size_t(set_mask_ ? line & set_mask_ : line % std::uint64_t(sets_));
    }
    struct Way {
        std::uint64_t line = 0;
        std::uint64_t ready = 0;
        std::uint64_t last_use = 0; // LRU stamp; 0 = never used (invalid)
        bool valid = false;
    };
    int sets_, ways_;
    std::uint64_t set_mask_ = 0;  // sets_ − 1 when sets_ is a power of two > 1, else 0
    std::vector<Way> ways_array_; // sets_ × ways_
    std::uint64_t stamp_ = 0;
    std::uint64_t hits_ = 0, misses_ = 0;
};

} // namespace texsim::timing
