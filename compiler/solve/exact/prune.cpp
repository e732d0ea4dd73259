#include "solve/exact/prune.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solve/worker_pool.hpp"

namespace ipomdpc::solve::exact {

namespace {
// a > c lexicographically (the first state where they differ decides).
bool LexGreater(const double* a, const double* c, int rows) {
  for (int s = 0; s < rows; ++s) {
    if (a[s] > c[s]) return true;
    if (a[s] < c[s]) return false;
  }
  return false;
}
}  // namespace

int LexBestAt(const Eigen::Ref<const Eigen::MatrixXd>& vectors, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(vectors.cols());
  if (n == 0) return -1;
  const int rows = static_cast<int>(vectors.rows());
  // Values at b (one matrix-vector product) into a reused buffer: this runs for every seed and
  // every LP of every prune.
  thread_local Eigen::VectorXd v;
  v.resize(n);
  v.noalias() = vectors.transpose() * b;
  const double m = v.maxCoeff();
  double tie = 1e-12 * std::max(1.0, std::abs(m));
  int best = -1;
  for (int i = 0; i < n; ++i) {
    if (v[i] < m - tie) continue;
    if (best < 0 || LexGreater(vectors.col(i).data(), vectors.col(best).data(), rows)) best = i;
  }
  return best;
}

int LexBestAtCorner(const Eigen::Ref<const Eigen::MatrixXd>& vectors, int s) {
  const int n = static_cast<int>(vectors.cols());
  if (n == 0) return -1;
  const int rows = static_cast<int>(vectors.rows());
  double m = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) m = std::max(m, vectors(s, i));
  const double tie = 1e-12 * std::max(1.0, std::abs(m));
  int best = -1;
  for (int i = 0; i < n; ++i) {
    if (vectors(s, i) < m - tie) continue;
    if (best < 0 || LexGreater(vectors.col(i).data(), vectors.col(best).data(), rows)) best = i;
  }
  return best;
}

bool PointwiseDominates(const double* u, const double* c, int n, double tolerance) {
  for (int s = 0; s < n; ++s)
    if (u[s] < c[s] - tolerance) return false;
  return true;
}

void MatrixCandidates::Get(int i, double* out) const {
  std::copy(m_.col(i).data(), m_.col(i).data() + m_.rows(), out);
}

void CrossSumCandidates::Get(int i, double* out) const {
  const int nb = static_cast<int>(b_.cols());
  const double* x = a_.col(i / nb).data();
  const double* y = b_.col(i % nb).data();
  for (int s = 0; s < a_.rows(); ++s) out[s] = x[s] + y[s];
}

int CrossSumCandidates::BestAt(const Eigen::VectorXd& b) const {
  return LexBestAt(a_, b) * static_cast<int>(b_.cols()) + LexBestAt(b_, b);
}

bool MatrixCandidates::Split(std::unique_ptr<Candidates>* lo, std::unique_ptr<Candidates>* hi,
                             int* offset) const {
  const int n = static_cast<int>(m_.cols());
  if (n < 2) return false;
  const int h = n / 2;
  *lo = std::make_unique<MatrixCandidates>(m_.leftCols(h));
  *hi = std::make_unique<MatrixCandidates>(m_.rightCols(n - h));
  *offset = h;
  return true;
}

bool CrossSumCandidates::Split(std::unique_ptr<Candidates>* lo, std::unique_ptr<Candidates>* hi,
                               int* offset) const {
  const int na = static_cast<int>(a_.cols()), nb = static_cast<int>(b_.cols());
  if (na >= 2) {
    const int h = na / 2;
    *lo = std::make_unique<CrossSumCandidates>(a_.leftCols(h), b_);
    *hi = std::make_unique<CrossSumCandidates>(a_.rightCols(na - h), b_);
    *offset = h * nb;
    return true;
  }
  if (nb >= 2) {
    const int h = nb / 2;
    *lo = std::make_unique<CrossSumCandidates>(a_, b_.leftCols(h));
    *hi = std::make_unique<CrossSumCandidates>(a_, b_.rightCols(nb - h));
    *offset = h;
    return true;
  }
  return false;
}

namespace {
PruneResult PruneWhole(const Candidates& cand, const std::vector<Eigen::VectorXd>& seeds,
                       PruneContext& ctx);
}  // namespace

// Two states: every vector is a line v(p) = a0 + (a1 - a0) p over p = b(s1) in [0, 1], and the
// parsimonious set is the upper envelope of the lines over [0, 1]: no LP is needed. The envelope
// of a cross-sum is the sum of the parts' envelopes, so its lines come from merging their
// breakpoints, without forming the |A| |B| sums. Then, as Lark's filter does, envelope lines
// that add at most the tolerance are dropped, one at a time in index order, as long as the
// envelope of what remains stays within the tolerance of the whole envelope everywhere (so every
// candidate is within the tolerance of the kept set, as with the filter).
namespace {

struct Line {
  int index;  // candidate index
  double v0, v1;
  double slope() const { return v1 - v0; }
  double at(double p) const { return v0 + (v1 - v0) * p; }
};

// Pieces of an upper envelope over [0, 1], left to right: line k shows from start[k] on.
struct Envelope {
  std::vector<Line> line;
  std::vector<double> start;
  double end(size_t k) const { return k + 1 < start.size() ? start[k + 1] : 1.0; }
};

// Among lines of equal slope, the larger value wins, then the lexicographically larger vector
// (the same here), then the lower index: so a tie never depends on the input order.
bool Before(const Line& a, const Line& b) {
  if (a.slope() != b.slope()) return a.slope() < b.slope();
  if (a.v0 != b.v0) return a.v0 > b.v0;
  return a.index < b.index;
}

// The upper envelope over [0, 1] of `lines` (the monotone-chain hull, O(n log n)).
Envelope UpperEnvelope(std::vector<Line> lines) {
  std::sort(lines.begin(), lines.end(), Before);
  Envelope e;
  auto meet = [](const Line& a, const Line& b) { return (a.v0 - b.v0) / (b.slope() - a.slope()); };
  for (size_t i = 0; i < lines.size(); ++i) {
    const Line& l = lines[i];
    if (i > 0 && l.slope() == lines[i - 1].slope()) continue;  // a better parallel came first
    while (!e.line.empty()) {
      const double x = meet(e.line.back(), l);  // where l overtakes the last line
      if (x >= 1.0) break;                       // never within [0, 1]: l is not shown
      if (x <= e.start.back()) {                 // l overtakes before the last line shows
        e.line.pop_back();
        e.start.pop_back();
        continue;
      }
      e.line.push_back(l);
      e.start.push_back(x);
      break;
    }
    if (e.line.empty()) {
      e.line.push_back(l);
      e.start.push_back(0.0);
    }
  }
  // A line that only shows where it is overtaken (x >= 1 for every later line) stays last;
  // lines whose piece ends left of 0 were popped by the next, which then starts at <= 0.
  for (double& x : e.start) x = std::max(x, 0.0);
  return e;
}

Line LineOf(const Candidates& cand, int i) {
  double v[2];
  cand.Get(i, v);
  return {i, v[0], v[1]};
}

Envelope EnvelopeOf(const Candidates& cand) {
  if (const auto* cross = dynamic_cast<const CrossSumCandidates*>(&cand)) {
    // Sum of the parts' envelopes: a piece per interval between consecutive breakpoints.
    const Envelope a = EnvelopeOf(MatrixCandidates(cross->a()));
    const Envelope b = EnvelopeOf(MatrixCandidates(cross->b()));
    const int nb = static_cast<int>(cross->b().cols());
    Envelope e;
    size_t i = 0, j = 0;
    double x = 0.0;
    for (;;) {
      e.line.push_back(LineOf(cand, a.line[i].index * nb + b.line[j].index));
      e.start.push_back(x);
      const double xa = a.end(i), xb = b.end(j);
      x = std::min(xa, xb);
      if (x >= 1.0) break;
      if (xa == x) ++i;
      if (xb == x) ++j;
    }
    return e;
  }
  std::vector<Line> lines(cand.size());
  for (int i = 0; i < cand.size(); ++i) lines[i] = LineOf(cand, i);
  return UpperEnvelope(std::move(lines));
}

}  // namespace

PruneResult PruneTwoStates(const Candidates& cand, PruneContext& ctx) {
  PruneResult out;
  if (cand.size() == 0) return out;
  if (ctx.stop && ctx.stop->ShouldStop()) {
    out.stopped = true;
    return out;
  }
  const Envelope whole = EnvelopeOf(cand);
  const std::vector<Line>& line = whole.line;  // left to right, slopes increasing
  const int k = static_cast<int>(line.size());
  // The kept envelope as a list of whole's pieces: removing a line hands its piece to its two
  // neighbours, which then meet inside it.
  std::vector<int> prev(k), next(k);
  for (int t = 0; t < k; ++t) {
    prev[t] = t - 1;
    next[t] = t + 1 < k ? t + 1 : -1;
  }
  auto meet = [&](int a, int b) {  // where b (steeper) overtakes a
    return (line[a].v0 - line[b].v0) / (line[b].slope() - line[a].slope());
  };
  auto piece = [&](int t, double* lo, double* hi) {
    *lo = prev[t] >= 0 ? std::clamp(meet(prev[t], t), 0.0, 1.0) : 0.0;
    *hi = next[t] >= 0 ? std::clamp(meet(t, next[t]), 0.0, 1.0) : 1.0;
  };
  auto whole_at = [&](double x) {
    const size_t t = std::upper_bound(whole.start.begin(), whole.start.end(), x) - whole.start.begin();
    return line[t == 0 ? 0 : t - 1].at(x);
  };
  std::vector<char> alive(k, 1);
  if (ctx.tolerance > 0.0 && k > 1) {
    std::vector<int> by_index(k);
    for (int t = 0; t < k; ++t) by_index[t] = t;
    std::sort(by_index.begin(), by_index.end(), [&](int x, int y) { return line[x].index < line[y].index; });
    int left = k;
    for (int t : by_index) {
      if (left == 1) break;
      const int a = prev[t], b = next[t];
      double lo, hi;
      piece(t, &lo, &hi);
      // What shows on t's piece once it is gone: the higher of its neighbours.
      auto rest = [&](double x) {
        double m = -std::numeric_limits<double>::infinity();
        if (a >= 0) m = std::max(m, line[a].at(x));
        if (b >= 0) m = std::max(m, line[b].at(x));
        return m;
      };
      // whole - rest is piecewise linear on [lo, hi], bending where whole does or where the
      // neighbours cross: its largest value is at one of those points.
      double gap = std::max(whole_at(lo) - rest(lo), whole_at(hi) - rest(hi));
      if (a >= 0 && b >= 0) {
        const double x = std::clamp(meet(a, b), lo, hi);
        gap = std::max(gap, whole_at(x) - rest(x));
      }
      for (auto it = std::upper_bound(whole.start.begin(), whole.start.end(), lo);
           it != whole.start.end() && *it < hi && gap <= ctx.tolerance; ++it)
        gap = std::max(gap, whole_at(*it) - rest(*it));
      if (gap > ctx.tolerance) continue;
      alive[t] = 0;  // the whole envelope is still within the tolerance
      --left;
      if (a >= 0) next[a] = b;
      if (b >= 0) prev[b] = a;
    }
  }
  // Ascending candidate index, each with the middle of its piece of the kept envelope.
  std::vector<int> order;
  for (int t = 0; t < k; ++t)
    if (alive[t]) order.push_back(t);
  std::sort(order.begin(), order.end(), [&](int x, int y) { return line[x].index < line[y].index; });
  for (int t : order) {
    double lo, hi;
    piece(t, &lo, &hi);
    const double m = 0.5 * (lo + hi);
    Eigen::VectorXd b(2);
    b << 1.0 - m, m;
    out.kept.push_back(line[t].index);
    out.witnesses.push_back(b);
  }
  return out;
}

PruneResult Prune(const Candidates& cand, const std::vector<Eigen::VectorXd>& seeds,
                  PruneContext& ctx) {
  if (cand.dim() == 2 && !ctx.lp->exact()) return PruneTwoStates(cand, ctx);
  std::unique_ptr<Candidates> part[2];
  int offset = 0;
  if (!ctx.split || cand.size() < kSplitPrune || !cand.Split(&part[0], &part[1], &offset))
    return PruneWhole(cand, seeds, ctx);
  // Each half on its own, then their union once more.
  PruneResult half[2];
  PruneContext sub[2];
  for (int k = 0; k < 2; ++k) {
    sub[k].tolerance = ctx.tolerance;
    sub[k].stop = ctx.stop;
    sub[k].split = false;
  }
  const bool parallel = ctx.pool && ctx.pool->size() >= 2 && ctx.lp2;
  sub[0].lp = ctx.lp;
  sub[1].lp = parallel ? ctx.lp2 : ctx.lp;
  auto run = [&](int k, int) { half[k] = PruneWhole(*part[k], seeds, sub[k]); };
  if (parallel) {
    ctx.pool->Run(2, run);
  } else {
    run(0, 0);
    run(1, 0);
  }
  ctx.lps += sub[0].lps + sub[1].lps;
  PruneResult out;
  if (half[0].stopped || half[1].stopped) {
    out.stopped = true;
    return out;
  }
  const int S = cand.dim();
  std::vector<int> index;  // union member -> candidate index (ascending)
  // The caller's seeds first (they find the overall winners), then the halves' witnesses.
  std::vector<Eigen::VectorXd> union_seeds = seeds;
  for (int k = 0; k < 2; ++k)
    for (size_t t = 0; t < half[k].kept.size(); ++t) {
      index.push_back(half[k].kept[t] + (k ? offset : 0));
      union_seeds.push_back(half[k].witnesses[t]);
    }
  Eigen::MatrixXd u(S, static_cast<Eigen::Index>(index.size()));
  for (size_t t = 0; t < index.size(); ++t) cand.Get(index[t], u.col(t).data());
  PruneContext last = ctx;
  last.split = false;
  last.lps = 0;
  PruneResult r = PruneWhole(MatrixCandidates(u), union_seeds, last);
  ctx.lps += last.lps;
  if (r.stopped) {
    out.stopped = true;
    return out;
  }
  for (size_t t = 0; t < r.kept.size(); ++t) {
    out.kept.push_back(index[r.kept[t]]);
    out.witnesses.push_back(std::move(r.witnesses[t]));
  }
  return out;
}

namespace {

// The winners of one prune: the candidates kept so far, each with the belief it won at and its
// values (|S| each, contiguous, as the dominance LP reads them), and every candidate's state.
// Adding a winner adds it to the LP's competitors.
class WinnerSet {
 public:
  WinnerSet(const Candidates& cand, DominanceLp& lp)
      : cand_(cand), lp_(lp), S_(cand.dim()), state_(static_cast<size_t>(cand.size()), kUndecided) {
    lp_.Reset(S_);
  }
  bool undecided(int i) const { return state_[i] == kUndecided; }
  bool winner(int i) const { return state_[i] == kWinner; }
  bool discarded(int i) const { return state_[i] == kDiscarded; }
  void Discard(int i) { state_[i] = kDiscarded; }

  /// Candidate j wins at belief b.
  void Add(int j, const Eigen::VectorXd& b) {
    state_[j] = kWinner;
    winners_.push_back(j);
    witnesses_.push_back(b);
    const size_t off = values_.size();
    values_.resize(off + S_);
    cand_.Get(j, values_.data() + off);
    lp_.AddCompetitor(values_.data() + off);
  }

  /// Some winner is at least c - tolerance in every state.
  bool Dominates(const double* c, double tolerance) const {
    for (size_t w = 0; w < winners_.size(); ++w)
      if (PointwiseDominates(values_.data() + w * S_, c, S_, tolerance)) return true;
    return false;
  }

  /// The best winner's value at b.
  double BestValueAt(const Eigen::VectorXd& b) const {
    double best = -std::numeric_limits<double>::infinity();
    for (size_t w = 0; w < winners_.size(); ++w)
      best = std::max(best, Eigen::Map<const Eigen::VectorXd>(values_.data() + w * S_, S_).dot(b));
    return best;
  }

  /// The winners in ascending candidate order (independent of the order of discovery), with
  /// their witnesses.
  PruneResult Take() {
    std::vector<int> order(winners_.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
    std::sort(order.begin(), order.end(), [&](int x, int y) { return winners_[x] < winners_[y]; });
    PruneResult out;
    for (int k : order) {
      out.kept.push_back(winners_[k]);
      out.witnesses.push_back(std::move(witnesses_[k]));
    }
    return out;
  }

 private:
  enum : char { kUndecided = 0, kWinner = 1, kDiscarded = 2 };
  const Candidates& cand_;
  DominanceLp& lp_;
  const int S_;
  std::vector<char> state_;
  std::vector<int> winners_;
  std::vector<double> values_;  // winners' values, S per winner
  std::vector<Eigen::VectorXd> witnesses_;
};

PruneResult Stopped() {
  PruneResult out;
  out.stopped = true;
  return out;
}

// The winners that need no LP: the best candidate at each simplex corner, then at each given
// belief. With many states these loops are the bulk of a prune's work, so they poll the stop
// (false: stopped).
bool SeedWinners(const Candidates& cand, const std::vector<Eigen::VectorXd>& seeds, const PruneContext& ctx,
                 WinnerSet& w) {
  const int S = cand.dim();
  auto stopped = [&](int k) { return k % 64 == 63 && ctx.stop && ctx.stop->ShouldStop(); };
  for (int s = 0; s < S; ++s) {
    if (stopped(s)) return false;
    const int j = cand.BestAtCorner(s);
    if (!w.winner(j)) w.Add(j, Eigen::VectorXd::Unit(S, s));
  }
  for (size_t k = 0; k < seeds.size(); ++k) {
    const auto& b = seeds[k];
    if (stopped(static_cast<int>(k))) return false;
    if (b.size() != S) continue;
    const int j = cand.BestAt(b);
    if (!w.winner(j)) w.Add(j, b);
  }
  return true;
}

// Pointwise dominance among all candidates (when there are few): an undecided candidate that
// another one not discarded dominates within the tolerance is discarded; of two equal within
// the tolerance the lower index stays.
void DiscardDominated(const Candidates& cand, double tolerance, WinnerSet& w) {
  const int n = cand.size(), S = cand.dim();
  Eigen::MatrixXd all(S, n);
  for (int i = 0; i < n; ++i) cand.Get(i, all.col(i).data());
  for (int i = 0; i < n; ++i) {
    if (!w.undecided(i)) continue;
    const double* c = all.col(i).data();
    for (int j = 0; j < n; ++j) {
      if (j == i || w.discarded(j)) continue;
      const double* u = all.col(j).data();
      if (!PointwiseDominates(u, c, S, tolerance)) continue;
      if (!w.winner(j) && i < j && PointwiseDominates(c, u, S, tolerance)) continue;
      w.Discard(i);
      break;
    }
  }
}

// Lark's filter: each undecided candidate is kept when the LP finds a belief where it beats
// every winner by more than the tolerance; then the best candidate there wins (it may be a later
// one, and the candidate is tested again against the larger set). False: stopped.
bool LarkFilter(const Candidates& cand, PruneContext& ctx, WinnerSet& w) {
  const int n = cand.size(), S = cand.dim();
  DominanceLp& lp = *ctx.lp;
  std::vector<double> buf(S);
  for (int i = 0; i < n; ++i) {
    if (!w.undecided(i)) continue;
    cand.Get(i, buf.data());
    const double* c = buf.data();
    Eigen::Map<const Eigen::VectorXd> cv(c, S);
    while (w.undecided(i)) {
      if (ctx.stop && ctx.stop->ShouldStop()) return false;
      if (w.Dominates(c, ctx.tolerance)) {
        w.Discard(i);
        break;
      }
      LpResult r = lp.Maximize(c, ctx.tolerance);
      ++ctx.lps;
      if (!r.beats) {
        w.Discard(i);
        break;
      }
      const Eigen::VectorXd& b = r.belief;
      // Recompute the margin at the LP's belief; a floating-point LP may overstate it.
      if (!lp.exact() && cv.dot(b) - w.BestValueAt(b) <= ctx.tolerance) {
        w.Discard(i);
        break;
      }
      // Every candidate before i is decided: a winner is beaten at b, and a discarded one is
      // within the tolerance of the winners, so neither is best there.
      const int j = cand.BestAtFrom(b, i);
      w.Add(j == i || !w.undecided(j) ? i : j, b);  // j: and test i again against the larger set
    }
  }
  return true;
}

// Pointwise dominance, then Lark's filter: seed winners, discard dominated candidates, filter.
PruneResult PruneWhole(const Candidates& cand, const std::vector<Eigen::VectorXd>& seeds,
                       PruneContext& ctx) {
  if (cand.size() == 0) return PruneResult{};
  if (ctx.stop && ctx.stop->ShouldStop()) return Stopped();
  WinnerSet w(cand, *ctx.lp);
  if (!SeedWinners(cand, seeds, ctx, w)) return Stopped();
  if (cand.size() <= 256) DiscardDominated(cand, ctx.tolerance, w);
  if (!LarkFilter(cand, ctx, w)) return Stopped();
  return w.Take();
}

}  // namespace

}  // namespace ipomdpc::solve::exact
