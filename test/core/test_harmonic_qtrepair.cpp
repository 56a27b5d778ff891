// The quadtree kernel's certificate repair (harmonic/detail/certificate_repair.hpp) on a
// synthetic log u field: a certified slope towards a goal cell with a compact hump on it (the
// bilinear leaf interpolation's humps on Willow 2x, docs/harmonic.md "Quadtree kernel"). The
// old repair alone (64 rounds of 5-point means) leaves cells without a strictly better
// neighbour; with the priority flood every cell is certified (checked by this file's own move
// rule), the cells with a strictly ascending path to the goal in the input (this file's own
// fixed point) keep their value bit for bit, the others move by less than the hump's height.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "harmonic_nav/core/harmonic/detail/certificate_repair.hpp"

using harmonic_nav::harmonic::detail::CertificateRepair;
using harmonic_nav::harmonic::detail::repairCertificate;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int W = 48, H = 32;                       // inner cells; padded by a closed ring
constexpr long S = W + 2;                           // stride
constexpr int kGx = 2, kGy = 2;                     // the goal (inner coordinates)
constexpr double kHx = 33.0, kHy = 18.0, kR = 9.0;  // the hump: centre and radius
constexpr double kHeight = 2.0, kSlope = 0.05;

struct Field {
  std::vector<std::uint8_t> kind;  // 0 closed, 1 free, 2 goal
  std::vector<double> log;
};

std::size_t at(int x, int y) {
  return static_cast<std::size_t>((y + 1) * S + (x + 1));
}
double hump(int x, int y) {
  const double d = std::hypot(x - kHx, y - kHy);
  return d < kR ? kHeight * std::pow(std::cos(kPi * d / (2.0 * kR)), 2) : 0.0;
}

// A room with a diagonal wall (corner moves across it are not allowed), log u falling by kSlope
// per cell of distance from the goal, plus the hump when asked.
Field room(bool with_hump) {
  Field f;
  f.kind.assign(static_cast<std::size_t>(S * (H + 2)), 0);
  f.log.assign(f.kind.size(), -std::numeric_limits<double>::infinity());
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      f.kind[at(x, y)] = 1;
      f.log[at(x, y)] = -kSlope * std::hypot(x - kGx, y - kGy) + (with_hump ? hump(x, y) : 0.0);
    }
  for (int k = 0; k < 5; ++k) f.kind[at(24 + k, 22 + k)] = 0;
  f.kind[at(kGx, kGy)] = 2;
  return f;
}

bool open(const Field& f, std::size_t q) {
  return f.kind[q] == 1 || f.kind[q] == 2;
}
double value(const Field& f, std::size_t q) {
  return f.kind[q] == 2 ? 0.0 : (f.kind[q] == 1 ? f.log[q] : -1e300);
}

// The allowed moves of the certificate (solver_certificate.cpp): 8 neighbours, a diagonal only
// with both cells beside it open.
template <class Visit>
void forEachMove(const Field& f, int x, int y, Visit&& visit) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const std::size_t q = at(x + dx, y + dy);
      if (!open(f, q)) continue;
      if (dx != 0 && dy != 0 && (!open(f, at(x + dx, y)) || !open(f, at(x, y + dy)))) continue;
      visit(q);
    }
}

std::size_t uncertified(const Field& f) {
  std::size_t bad = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (f.kind[at(x, y)] != 1) continue;
      bool better = false;
      forEachMove(f, x, y, [&](std::size_t q) { better |= value(f, q) > value(f, at(x, y)); });
      if (!better) ++bad;
    }
  return bad;
}

// The cells with a strictly ascending allowed path to the goal: the goal, then (to a fixed
// point) every free cell with an allowed move to such a cell of strictly larger value.
std::vector<std::uint8_t> ascending(const Field& f) {
  std::vector<std::uint8_t> a(f.kind.size(), 0);
  a[at(kGx, kGy)] = 1;
  for (bool grew = true; grew;) {
    grew = false;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const std::size_t p = at(x, y);
        if (a[p] || f.kind[p] != 1) continue;
        forEachMove(f, x, y, [&](std::size_t q) {
          if (a[q] && value(f, q) > value(f, p)) a[p] = 1;
        });
        grew |= a[p] != 0;
      }
  }
  return a;
}

std::vector<std::size_t> allFree(const Field& f) {
  std::vector<std::size_t> c;
  for (std::size_t p = 0; p < f.kind.size(); ++p)
    if (f.kind[p] == 1) c.push_back(p);
  return c;
}

}  // namespace

TEST(HarmonicQtRepair, TheFieldWithoutTheHumpIsCertified) {
  EXPECT_EQ(uncertified(room(false)), 0u);
  EXPECT_GT(uncertified(room(true)), 0u);
}

// The defect: the 5-point rounds alone (the repair before the flood) leave uncertified cells.
TEST(HarmonicQtRepair, TheLocalRoundsAloneLeaveTheHump) {
  Field f = room(true);
  const CertificateRepair r = repairCertificate(f.kind, S, f.log, allFree(f), 64, false);
  EXPECT_GT(r.mean_repairs, 0u);
  EXPECT_GT(r.left, 0u);
  EXPECT_GT(uncertified(f), 0u);
  EXPECT_EQ(r.flood_changed, 0u);
}

// The fix: the same rounds, then the flood (local boxes, grown as needed).
TEST(HarmonicQtRepair, TheFloodCertifiesEveryCellAndKeepsTheAscendingOnes) {
  const Field in = room(true);
  Field f = in;
  const CertificateRepair r = repairCertificate(f.kind, S, f.log, allFree(f));
  EXPECT_GT(r.left, 0u);
  EXPECT_GT(r.flood_changed, 0u);
  EXPECT_EQ(uncertified(f), 0u);
  std::size_t moved = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t p = at(x, y);
      if (in.kind[p] != 1) continue;
      if (hump(x, y) == 0.0 && std::hypot(x - kHx, y - kHy) > kR + 1.0) {
        EXPECT_EQ(f.log[p], in.log[p]) << x << "," << y;  // bit for bit outside the hump
      }
      const double d = in.log[p] - f.log[p];
      EXPECT_LT(std::abs(d), kHeight) << x << "," << y;
      moved += f.log[p] != in.log[p];
    }
  EXPECT_GE(moved, r.flood_changed);
  EXPECT_LT(moved, static_cast<std::size_t>(kPi * kR * kR));
}

// The bottleneck of each cell: the largest, over the allowed paths to the goal, of the smallest
// value on the path after the cell (the goal counts 0), by a fixed point from -inf.
std::vector<double> bottleneck(const Field& f) {
  std::vector<double> b(f.kind.size(), -std::numeric_limits<double>::infinity());
  b[at(kGx, kGy)] = std::numeric_limits<double>::infinity();
  for (bool grew = true; grew;) {
    grew = false;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const std::size_t p = at(x, y);
        if (f.kind[p] != 1) continue;
        forEachMove(f, x, y, [&](std::size_t q) {
          const double v = std::min(value(f, q), b[q]);
          if (v > b[p]) {
            b[p] = v;
            grew = true;
          }
        });
      }
  }
  return b;
}

// The flood alone (no local rounds), over the whole grid and over local boxes: both certify
// every cell and keep every cell with a strictly ascending path. The whole-grid flood is the
// priority flood's least change: a cell changes exactly when it is at or above its bottleneck
// (this file's fixed point), and goes to just below it.
TEST(HarmonicQtRepair, TheFloodLowersExactlyTheCellsAboveTheirBottleneck) {
  const Field in = room(true);
  const std::vector<std::uint8_t> a = ascending(in);
  const std::vector<double> b = bottleneck(in);
  for (int margin : {8, 1 << 20}) {
    const bool whole = margin > W;
    Field f = in;
    const CertificateRepair r = repairCertificate(f.kind, S, f.log, allFree(f), 0, true, margin);
    EXPECT_EQ(r.mean_repairs, 0u);
    EXPECT_EQ(r.whole_grid, whole);
    EXPECT_EQ(uncertified(f), 0u) << margin;
    std::size_t above = 0, kept = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const std::size_t p = at(x, y);
        if (in.kind[p] != 1) continue;
        kept += a[p];
        if (a[p]) {
          EXPECT_EQ(f.log[p], in.log[p]) << margin << ": " << x << "," << y;
        }
        EXPECT_LE(f.log[p], in.log[p]) << margin << ": " << x << "," << y;
        EXPECT_LT(in.log[p] - f.log[p], kHeight) << margin << ": " << x << "," << y;
        if (!whole) continue;
        if (in.log[p] >= b[p]) {
          ++above;
          EXPECT_LT(f.log[p], b[p]) << x << "," << y;
          EXPECT_GT(f.log[p], b[p] - 1e-9) << x << "," << y;
        } else {
          EXPECT_EQ(f.log[p], in.log[p]) << x << "," << y;
        }
      }
    EXPECT_GT(kept, 0u);
    if (whole) {
      EXPECT_GT(above, 0u);
      EXPECT_EQ(r.flood_changed, above);
    }
  }
}
