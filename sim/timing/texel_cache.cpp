#include "timing/texel_cache.hpp"

#include <string>

#include "texsim/error.hpp"

namespace texsim::timing {

TexelCache::TexelCache(std::int64_t size_bytes, int ways, int line_bytes) : ways_(ways) {
    const std::int64_t lines = size_bytes / line_bytes;
    if (lines < ways)
        throw InputError("cache", "cache of " + std::to_string(size_bytes) + " bytes holds " +
                                      std::to_string(lines) + " lines of " +
                                      std::to_string(line_bytes) + " bytes, fewer than its " +
                                      std::to_string(ways) + " ways");
    sets_ = int(lines / ways);
    if (sets_ > 1 && (sets_ & (sets_ - 1)) == 0) set_mask_ = std::uint64_t(sets_ - 1);
    ways_array_.resize(std::size_t(sets_) * std::size_t(ways_));
}

TexelCache::Probe TexelCache::probe(std::uint64_t line) const {
    const std::size_t set = set_of(line);
    for (int w = 0; w < ways_; ++w) {
        const Way& way = ways_array_[set * std::size_t(ways_) + std::size_t(w)];
        if (way.valid && way.line == line) return {true, way.ready};
    }
    return {false, 0};
}

TexelCache::Probe TexelCache::access(std::uint64_t line, std::uint64_t fill_ready) {
    const std::size_t set = set_of(line);
    Way* base = &ways_array_[set * std::size_t(ways_)];
    ++stamp_;
    Way* victim = base;
    for (int w = 0; w < ways_; ++w) {
        Way& way = base[w];
        if (way.valid && way.line == line) {
            way.last_use = stamp_;
            ++hits_;
            return {true, way.ready};
        }
        if (!way.valid) {
            if (victim->valid) victim = &way; // prefer an invalid way (the first one)
        } else if (victim->valid && way.last_use < victim->last_use) {
            victim = &way;
        }
    }
    ++misses_;
    *victim = Way{line, fill_ready, stamp_, true};
    return {false, fill_ready};
}

void TexelCache::warm(std::uint64_t line) {
    const std::uint64_t hits = hits_, misses = misses_;
    access(line, 0);
    hits_ = hits;
    misses_ = misses;
}

} // namespace texsim::timing
