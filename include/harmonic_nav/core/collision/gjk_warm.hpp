// GJK with temporal coherence (seed 003, section 4.1: "the temporal coherence between two time
// instants can be exploited by initializing the algorithm with the final simplex from the
// previous distance computation"). libccd's GJK intersection (ccdGJKIntersect, the test that
// collision::intersect() runs) takes its first search direction from a callback; here that
// direction is the last search direction of the previous query of the same pair (a separating
// direction when that one was apart), kept per "slot" by the caller (e.g. per obstacle and
// move). libccd has no hook for a whole first simplex, so only the direction is carried over.
// Each query counts libccd's support-mapping calls (one per GJK iteration plus the first), so
// that the saving can be measured against the cold start. The 2D shapes become thin prisms as in
// collision_ccd.cpp (A in z [-h, h], B in [-h/2, h/2]). Compiled in src/core/collision_warm.cpp.
#pragma once

#include <array>
#include <cstddef>
#include <unordered_map>

#include "harmonic_nav/core/collision/collision.hpp"

namespace harmonic_nav {
namespace collision {

/// How GJK's first search direction is chosen.
enum class GjkStart {
  kDefault,  ///< libccd's ccdFirstDirDefault, (1, 0, 0): what collision::intersect() does
  kCentres,  ///< from A's centre to B's (as the project's own 2D GJK starts)
  kGiven,    ///< the direction passed in (a warm start)
};

/// One traced libccd GJK intersection query.
struct GjkTrace {
  CollisionStatus status = CollisionStatus::kSeparated;
  int support_calls = 0;                    ///< support mappings of A - B evaluated
  std::array<double, 3> last_dir{1, 0, 0};  ///< the last search direction (to warm the next query)
};

/// libccd's GJK intersection of A and B from the chosen first direction (`dir` for kGiven;
/// a zero or non-finite dir falls back to kDefault).
GjkTrace intersectGjkTraced(const PlacedShape& a, const PlacedShape& b, GjkStart start,
                            const std::array<double, 3>& dir = {1, 0, 0});

/// Warm starts across time steps: slot -> the last search direction of that slot's previous query.
class GjkWarmStart {
 public:
  /// Queries A against B for `slot`: from the slot's previous direction when its previous
  /// query found the pair apart (then that direction separates, and GJK usually confirms it
  /// at once), else from the centres (kCentres; libccd's fixed (1, 0, 0) is worse on average,
  /// see docs/firebird.md). Remembers the new direction, or forgets it when they intersect.
  CollisionStatus intersect(std::size_t slot, const PlacedShape& a, const PlacedShape& b) {
    const auto it = dirs_.find(slot);
    const GjkTrace t = it == dirs_.end() ? intersectGjkTraced(a, b, GjkStart::kCentres)
                                         : intersectGjkTraced(a, b, GjkStart::kGiven, it->second);
    if (t.status == CollisionStatus::kSeparated) {
      dirs_[slot] = t.last_dir;
    } else if (it != dirs_.end()) {
      dirs_.erase(it);
    }
    ++queries_;
    support_calls_ += t.support_calls;
    return t.status;
  }
  long queries() const { return queries_; }
  long supportCalls() const { return support_calls_; }
  void clear() { dirs_.clear(); }

 private:
  std::unordered_map<std::size_t, std::array<double, 3>> dirs_;
  long queries_ = 0;
  long support_calls_ = 0;
};

}  // namespace collision
}  // namespace harmonic_nav
