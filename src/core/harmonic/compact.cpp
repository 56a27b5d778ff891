// The compact layout of the finest scaled level and its sweeps (harmonic/detail/compact.hpp).
#include "harmonic_nav/core/harmonic/detail/compact.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <thread>

namespace harmonic_nav {
namespace harmonic {
namespace detail {

template <class C>
CompactScaled<C>::CompactScaled(const ScaledView& view, CompactOrder order) : order_(order) {
  if (view.kind == nullptr || view.v == nullptr)
    throw std::invalid_argument("CompactScaled: the solver has no scaled state (not kScaled, "
                                "deferred or quadtree)");
  const std::size_t S = view.stride;
  const std::size_t n = S * (static_cast<std::size_t>(view.height) + 2);
  auto open = [&](std::size_t p) { return view.kind[p] == 1 || view.kind[p] == 2; };
  auto colour = [&](std::size_t p) { return static_cast<int>((p % S + p / S) & 1U); };
  // cells in layout order: row-major (padded index), red-black: red first
  std::vector<std::size_t> scan;
  for (std::size_t p = 0; p < n; ++p)
    if (open(p)) scan.push_back(p);
  if (order == CompactOrder::kLexicographic) {
    cell_ = scan;
  } else {
    // padded (x + 1) + (y + 1) has the parity of x + y: red = even
    for (int c = 0; c < 2; ++c)
      for (std::size_t p : scan)
        if (colour(p) == c) cell_.push_back(p);
    red_ = 0;
    for (std::size_t p : scan) red_ += colour(p) == 0 ? 1 : 0;
    shift_ = 1;
  }
  const std::size_t m = cell_.size();
  if (order == CompactOrder::kLexicographic) red_ = m;
  if (m + 4 > static_cast<std::size_t>(INT32_MAX))
    throw std::invalid_argument("CompactScaled: too many cells for int32 indices");
  std::vector<std::int32_t> slot(n, 0);  // 0: the zero slot
  for (std::size_t i = 0; i < m; ++i) slot[cell_[i]] = static_cast<std::int32_t>(slotOf(i));
  const std::size_t nslots = m + 3 + shift_;
  const std::int32_t one = static_cast<std::int32_t>(nslots - 1);
  w_.assign(nslots, 0.0);
  w_[nslots - 1] = 1.0;
  for (auto* a : {&cw_, &ce_, &cn_, &cs_}) a->assign(m, C(0));
  in_.assign(m, 0);
  is_.assign(m, 0);
  if (order == CompactOrder::kRedBlack) iw_.assign(m, 0);
  unknowns_ = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t p = cell_[i];
    w_[slotOf(i)] = view.v[p];
    if (view.kind[p] == 2) {  // goal: w = 1 through the one slot
      w_[slotOf(i)] = 1.0;
      cn_[i] = C(1);
      in_[i] = one;
      if (order == CompactOrder::kRedBlack)
        iw_[i] = i < red_ ? static_cast<std::int32_t>(red_ + 1) : 0;
      continue;
    }
    ++unknowns_;
    cw_[i] = static_cast<C>(view.cW[p]);
    ce_[i] = static_cast<C>(view.cE[p]);
    cn_[i] = static_cast<C>(view.cN[p]);
    cs_[i] = static_cast<C>(view.cS[p]);
    in_[i] = slot[p + S];
    is_[i] = slot[p - S];
    if (order == CompactOrder::kRedBlack) {
      // east = west + 1 (the next cell of the other colour when both are open)
      if (slot[p - 1] != 0) iw_[i] = slot[p - 1];
      else if (slot[p + 1] != 0) iw_[i] = slot[p + 1] - 1;
      else iw_[i] = i < red_ ? static_cast<std::int32_t>(red_ + 1) : 0;  // 0 slot + other colour
    }
  }
  for (std::size_t p : scan)
    if (view.kind[p] == 1) slot_of_unknown_.push_back(slot[p]);
  if (order == CompactOrder::kRedBlack) buildSegments();
}

// Greedy segments within each colour: a cell joins the open segment if every neighbour with a
// nonzero coefficient lies at the segment's offset for it (an offset not yet fixed takes the
// cell's) and all reads of the segment stay in the window of slots the pass does not write
// (the other colour and the 0/1 slots). Offsets left free point into the window.
template <class C>
void CompactScaled<C>::buildSegments() {
  const std::size_t m = cell_.size();
  segs_.clear();
  for (int colour = 0; colour < 2; ++colour) {
    const std::size_t a = colour == 0 ? 0 : red_, b = colour == 0 ? red_ : m;
    // the window of readable slots: red reads [r + 1, m + 3], black [0, r + 1]
    const long lo = colour == 0 ? static_cast<long>(red_) + 1 : 0;
    const long hi = colour == 0 ? static_cast<long>(m) + 3 : static_cast<long>(red_) + 1;
    std::size_t i = a;
    while (i < b) {
      Segment sg{static_cast<std::int32_t>(i), static_cast<std::int32_t>(i), 0, 0, 0};
      bool fixed[3] = {false, false, false};
      long off[3] = {0, 0, 0};
      const bool goal = in_[i] == static_cast<std::int32_t>(w_.size() - 1);
      for (; i < b; ++i) {
        const long ii = static_cast<long>(i);
        // the cell's constraints: W (iw also carries E), N, S
        const bool need[3] = {cw_[i] != C(0) || ce_[i] != C(0), cn_[i] != C(0), cs_[i] != C(0)};
        const long want[3] = {iw_[i] - ii, in_[i] - ii, is_[i] - ii};
        const bool is_goal = in_[i] == static_cast<std::int32_t>(w_.size() - 1);
        if (is_goal != goal || (goal && i > static_cast<std::size_t>(sg.begin))) break;
        bool ok = true;
        long nf[3];
        bool nfx[3];
        for (int d = 0; d < 3; ++d) {
          nfx[d] = fixed[d] || need[d];
          nf[d] = fixed[d] ? off[d] : want[d];
          if (fixed[d] && need[d] && want[d] != off[d]) ok = false;
          if (!goal && nfx[d]) {  // the reads of [begin, i] at this offset stay in the window
            const long extra = d == 0 ? 1 : 0;
            if (sg.begin + nf[d] < lo || ii + nf[d] + extra > hi) ok = false;
          }
        }
        const long len = ii - sg.begin + 1;
        if (!goal && len + 1 > hi - lo) ok = false;  // room for the free offsets
        if (!ok && i > static_cast<std::size_t>(sg.begin)) break;
        for (int d = 0; d < 3; ++d) {
          fixed[d] = nfx[d];
          off[d] = nf[d];
        }
      }
      sg.end = static_cast<std::int32_t>(i);
      for (int d = 0; d < 3; ++d)
        if (!fixed[d]) off[d] = lo - sg.begin;
      sg.dw = static_cast<std::int32_t>(off[0]);
      sg.dn = static_cast<std::int32_t>(off[1]);
      sg.ds = static_cast<std::int32_t>(off[2]);
      segs_.push_back(sg);
    }
    if (colour == 0) red_segs_ = segs_.size();
  }
}

template <class C>
double CompactScaled<C>::bytesPerUpdate(bool indexed) const {
  const double coef = 4.0 * sizeof(C), w = 8.0;
  if (order_ == CompactOrder::kLexicographic) return coef + 2 * 4.0 + w;
  if (indexed) return coef + 3 * 4.0 + 2 * w;
  return coef + 2 * w +
         static_cast<double>(sizeof(Segment)) * static_cast<double>(segs_.size()) /
             static_cast<double>(std::max<std::size_t>(1, cell_.size()));
}

namespace {

// The forward sweep with the loop-carried multiply-add fused (one rounding fewer per cell, so
// not the padded sweep's bits): the chain's latency is one FMA instead of a multiply and an add.
// Compiled for FMA whatever the build flags; called only where the CPU has it.
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define HARMONIC_NAV_COMPACT_FMA 1
#define HARMONIC_NAV_TARGET_FMA __attribute__((target("fma")))
#else
#define HARMONIC_NAV_COMPACT_FMA 0
#define HARMONIC_NAV_TARGET_FMA
#endif

template <class C>
HARMONIC_NAV_TARGET_FMA void forwardFused(double* ws, const C* cw, const C* ce,
                                                 const C* cn, const C* cs, const std::int32_t* in,
                                                 const std::int32_t* is, std::size_t m) {
  double* w = ws + 1;
  double prev = w[-1];
  for (std::size_t i = 0; i < m; ++i) {
    const double rest = static_cast<double>(ce[i]) * w[i + 1] +
                        static_cast<double>(cn[i]) * ws[in[i]] +
                        static_cast<double>(cs[i]) * ws[is[i]];
    prev = std::fma(static_cast<double>(cw[i]), prev, rest);
    w[i] = prev;
  }
}

}  // namespace

template <class C>
bool CompactScaled<C>::fusedAvailable() {
#if HARMONIC_NAV_COMPACT_FMA
  return __builtin_cpu_supports("fma");
#else
  return false;  // no run-time dispatch outside x86 with GCC/Clang
#endif
}

template <class C>
void CompactScaled<C>::gaussSeidelFused() {
  if (order_ != CompactOrder::kLexicographic || !fusedAvailable())
    throw std::logic_error("CompactScaled::gaussSeidelFused needs the lexicographic order and FMA");
  forwardFused(w_.data(), cw_.data(), ce_.data(), cn_.data(), cs_.data(), in_.data(), is_.data(),
               cell_.size());
}

template <class C>
void CompactScaled<C>::gaussSeidel(bool forward) {
  if (order_ != CompactOrder::kLexicographic)
    throw std::logic_error("CompactScaled::gaussSeidel needs the lexicographic order");
  double* ws = w_.data();
  double* w = ws + 1;  // cell i
  const C *cw = cw_.data(), *ce = ce_.data(), *cn = cn_.data(), *cs = cs_.data();
  const std::int32_t *in = in_.data(), *is = is_.data();
  const std::size_t m = cell_.size();
  // the neighbour just updated enters last: the loop-carried chain is one multiply-add, and the
  // order of the additions is the padded sweep's (solver_scaled.cpp, solver_multigrid.cpp), so
  // that in double the two give the same bits
  if (forward) {
    for (std::size_t i = 0; i < m; ++i) {
      const double rest = static_cast<double>(ce[i]) * w[i + 1] +
                          static_cast<double>(cn[i]) * ws[in[i]] +
                          static_cast<double>(cs[i]) * ws[is[i]];
      w[i] = rest + static_cast<double>(cw[i]) * w[i - 1];
    }
  } else {
    for (std::size_t i = m; i-- > 0;) {
      const double rest = static_cast<double>(cw[i]) * w[i - 1] +
                          static_cast<double>(cn[i]) * ws[in[i]] +
                          static_cast<double>(cs[i]) * ws[is[i]];
      w[i] = rest + static_cast<double>(ce[i]) * w[i + 1];
    }
  }
}

template <class C>
bool CompactScaled<C>::isGoal(std::size_t i) const {
  return in_[i] == static_cast<std::int32_t>(w_.size() - 1);
}

template <class C>
void CompactScaled<C>::gather(const double* padded) {
  for (std::size_t i = 0; i < cell_.size(); ++i)
    if (!isGoal(i)) w_[slotOf(i)] = padded[cell_[i]];
}

template <class C>
void CompactScaled<C>::scatter(double* padded) const {
  for (std::size_t i = 0; i < cell_.size(); ++i)
    if (!isGoal(i)) padded[cell_[i]] = w_[slotOf(i)];
}

// The padded residual's order of operations (HarmonicSolver::scaledMean: E, W, N, S).
template <class C>
void CompactScaled<C>::residual(double* padded) const {
  const double* ws = w_.data();
  for (std::size_t i = 0; i < cell_.size(); ++i) {
    if (isGoal(i)) continue;
    const std::size_t s = slotOf(i);
    const bool lex = order_ == CompactOrder::kLexicographic;
    const std::size_t wst = lex ? s - 1 : static_cast<std::size_t>(iw_[i]);
    const std::size_t e = lex ? s + 1 : wst + 1;
    const double g = static_cast<double>(ce_[i]) * ws[e] + static_cast<double>(cw_[i]) * ws[wst] +
                     static_cast<double>(cn_[i]) * ws[in_[i]] +
                     static_cast<double>(cs_[i]) * ws[is_[i]];
    padded[cell_[i]] = g - ws[s];
  }
}

template <class C>
void CompactScaled<C>::colourPass(std::size_t begin, std::size_t end, double omega) {
  double* ws = w_.data();
  const C *cw = cw_.data(), *ce = ce_.data(), *cn = cn_.data(), *cs = cs_.data();
  const std::int32_t *iw = iw_.data(), *in = in_.data(), *is = is_.data();
  double* own = ws + (begin < red_ ? 1 : 1 + shift_);  // cell i's slot: own[i]
  for (std::size_t i = begin; i < end; ++i) {
    const double g = static_cast<double>(ce[i]) * ws[iw[i] + 1] +
                     static_cast<double>(cw[i]) * ws[iw[i]] +
                     static_cast<double>(cn[i]) * ws[in[i]] +
                     static_cast<double>(cs[i]) * ws[is[i]];
    const double old = own[i];
    double nv = old + omega * (g - old);
    if (nv < 0.0) nv = g;
    own[i] = nv;
  }
}

template <class C>
void CompactScaled<C>::segmentPass(std::size_t s_begin, std::size_t s_end, double omega) {
  double* ws = w_.data();
  const C* __restrict cw = cw_.data();
  const C* __restrict ce = ce_.data();
  const C* __restrict cn = cn_.data();
  const C* __restrict cs = cs_.data();
  for (std::size_t k = s_begin; k < s_end; ++k) {
    const Segment& sg = segs_[k];
    const std::size_t b = static_cast<std::size_t>(sg.begin);
    const std::size_t len = static_cast<std::size_t>(sg.end - sg.begin);
    // all pointers start at the segment's first cell; the reads never alias the writes
    double* __restrict own = ws + slotOf(b);
    const double* __restrict pw = ws + (static_cast<long>(b) + sg.dw);
    const double* __restrict pn = ws + (static_cast<long>(b) + sg.dn);
    const double* __restrict ps = ws + (static_cast<long>(b) + sg.ds);
    const C *sw = cw + b, *se = ce + b, *sn = cn + b, *ss = cs + b;
    for (std::size_t t = 0; t < len; ++t) {
      const double g = static_cast<double>(se[t]) * pw[t + 1] +
                       static_cast<double>(sw[t]) * pw[t] +
                       static_cast<double>(sn[t]) * pn[t] + static_cast<double>(ss[t]) * ps[t];
      const double old = own[t];
      const double nv = old + omega * (g - old);
      own[t] = nv < 0.0 ? g : nv;
    }
  }
}

template <class C>
void CompactScaled<C>::redBlack(double omega, int threads, bool indexed) {
  if (order_ != CompactOrder::kRedBlack)
    throw std::logic_error("CompactScaled::redBlack needs the red-black order");
  const std::size_t m = cell_.size();
  const std::size_t range[3] = {0, red_, m};
  const std::size_t srange[3] = {0, red_segs_, segs_.size()};
  for (int c = 0; c < 2; ++c) {
    const std::size_t a = indexed ? range[c] : srange[c];
    const std::size_t b = indexed ? range[c + 1] : srange[c + 1];
    auto pass = [&](std::size_t x, std::size_t y) {
      if (indexed) colourPass(x, y, omega);
      else segmentPass(x, y, omega);
    };
    if (threads < 2 || range[c + 1] - range[c] < 20000) {
      pass(a, b);
      continue;
    }
    const std::size_t mid = a + (b - a) / 2;
    std::thread t([&] { pass(mid, b); });
    pass(a, mid);
    t.join();
  }
}

template <class C>
std::vector<double> CompactScaled<C>::unknownValues() const {
  std::vector<double> out;
  out.reserve(slot_of_unknown_.size());
  for (std::int32_t s : slot_of_unknown_) out.push_back(w_[static_cast<std::size_t>(s)]);
  return out;
}

template class CompactScaled<float>;
template class CompactScaled<double>;

}  // namespace detail
}  // namespace harmonic
}  // namespace harmonic_nav
