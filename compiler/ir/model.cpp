#include "ir/model.hpp"

#include <openssl/evp.h>

#include <charconv>
#include <cmath>
#include <cstring>

namespace ipomdpc::ir {

namespace {
int64_t Nonzeros(const std::vector<SparseMatrix>& ms) {
  int64_t n = 0;
  for (const auto& m : ms) n += m.nonZeros();
  return n;
}
int64_t SparseBytes(const std::vector<SparseMatrix>& ms) {
  int64_t b = 0;
  for (const auto& m : ms) b += m.nonZeros() * (8 + 4) + (m.outerSize() + 1) * 4;
  return b;
}
}  // namespace

int64_t Model::TransitionNonzeros() const { return Nonzeros(T); }
int64_t Model::ObservationNonzeros() const { return Nonzeros(O); }
int64_t Model::RewardNonzeros() const {
  int64_t n = 0;
  for (Eigen::Index i = 0; i < R.size(); ++i) n += R.data()[i] != 0.0;
  return n;
}
int64_t Model::MemoryBytes() const {
  return SparseBytes(T) + SparseBytes(O) + R.size() * 8 + start.size() * 8;
}

std::string FormatDouble(double v) {
  if (std::isnan(v)) return "nan";  // to_chars would print the sign bit of a NaN ("-nan" from 0/0)
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {

std::string RowName(const Model& m, const RowRef& r) {
  auto name = [](const std::vector<std::string>& names, int i) {
    return (i >= 0 && i < static_cast<int>(names.size())) ? "'" + names[i] + "'" : std::to_string(i);
  };
  switch (r.kind) {
    case RowRef::kTransition:
      return "T: action " + name(m.actions, r.action) + " from state " + name(m.states, r.state);
    case RowRef::kObservation:
      return "O: action " + name(m.actions, r.action) + " in state " + name(m.states, r.state);
    case RowRef::kStart:
      return "start";
    case RowRef::kReward:
      return "R: action " + name(m.actions, r.action) + " in state " + name(m.states, r.state);
  }
  return "";
}

// Checks one probability row given as (values, count); rescales when allowed.
// Returns false on error.
bool CheckRow(const Model& m, double* values, Eigen::Index n, const RowRef& ref,
              const ValidateOptions& opts, diag::Sink& sink, const LocateFn& locate) {
  // Located only when reporting: a front end may have to re-read its source to locate a row.
  auto loc = [&] { return locate ? locate(ref) : diag::Location{}; };
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double v = values[i];
    if (!std::isfinite(v)) {
      sink.Report(diag::Error(loc(), RowName(m, ref) + " has a non-finite probability"));
      return false;
    }
    if (v < 0.0) {
      sink.Report(diag::Error(loc(), RowName(m, ref) + " has a negative probability " + FormatDouble(v)));
      return false;
    }
    if (v > 1.0 + opts.tolerance) {
      sink.Report(diag::Error(loc(), RowName(m, ref) + " has a probability " + FormatDouble(v) + " above 1"));
      return false;
    }
    sum += v;
  }
  double off = std::fabs(sum - 1.0);
  if (off <= opts.tolerance) return true;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", std::isnan(sum) ? std::fabs(sum) : sum);  // "nan", never "-nan"
  if (sum > 0.0 && off <= opts.renormalize_tolerance) {
    for (Eigen::Index i = 0; i < n; ++i) values[i] /= sum;
    sink.Report(diag::Warning(loc(), "renormalized", RowName(m, ref) + " sums to " + buf + "; renormalized"));
    return true;
  }
  sink.Report(diag::Error(loc(), RowName(m, ref) + " sums to " + buf));
  return false;
}

}  // namespace

bool Validate(Model& m, const ValidateOptions& opts, diag::Sink& sink, const LocateFn& locate) {
  const int S = m.num_states(), A = m.num_actions(), Z = m.num_observations();
  bool ok = true;
  if (!(m.discount > 0.0 && m.discount <= 1.0)) {
    sink.Report(diag::Error(locate ? locate({RowRef::kStart, -1, -1}) : diag::Location{},
                            "discount " + FormatDouble(m.discount) + " is outside (0, 1]"));
    ok = false;
  }
  if (S < 1 || A < 1 || Z < 1) {
    sink.Report(diag::Error("the model needs at least one state, action and observation"));
    return false;
  }
  if (static_cast<int>(m.T.size()) != A || static_cast<int>(m.O.size()) != A || m.R.rows() != S ||
      m.R.cols() != A || m.start.size() != S) {
    sink.Report(diag::Error("internal: model arrays do not match the declared sizes"));
    return false;
  }
  for (int a = 0; a < A; ++a) {
    if (m.T[a].rows() != S || m.T[a].cols() != S || m.O[a].rows() != S || m.O[a].cols() != Z) {
      sink.Report(diag::Error("internal: T or O of action " + std::to_string(a) + " has the wrong shape"));
      return false;
    }
    m.T[a].makeCompressed();
    m.O[a].makeCompressed();
    for (int s = 0; s < S && ok; ++s) {
      auto begin = m.T[a].outerIndexPtr()[s], end = m.T[a].outerIndexPtr()[s + 1];
      ok = CheckRow(m, m.T[a].valuePtr() + begin, end - begin, {RowRef::kTransition, a, s}, opts, sink, locate);
    }
    for (int s = 0; s < S && ok; ++s) {
      auto begin = m.O[a].outerIndexPtr()[s], end = m.O[a].outerIndexPtr()[s + 1];
      ok = CheckRow(m, m.O[a].valuePtr() + begin, end - begin, {RowRef::kObservation, a, s}, opts, sink, locate);
    }
    if (!ok) return false;
  }
  for (int a = 0; a < A; ++a)
    for (int s = 0; s < S; ++s)
      if (!std::isfinite(m.R(s, a))) {
        sink.Report(diag::Error(locate ? locate({RowRef::kReward, a, s}) : diag::Location{},
                                RowName(m, {RowRef::kReward, a, s}) + " is not finite"));
        return false;
      }
  return CheckRow(m, m.start.data(), S, {RowRef::kStart, -1, -1}, opts, sink, locate) && ok;
}

std::optional<diag::Diagnostic> FirstValidationError(Model& m, const ValidateOptions& opts, diag::Sink& sink,
                                                     const LocateFn& locate) {
  diag::Sink local;
  const bool ok = Validate(m, opts, local, locate);
  const diag::Diagnostic* first_error = nullptr;
  for (const auto& d : local.diagnostics()) {
    if (d.severity == diag::Severity::kError) {
      if (!first_error) first_error = &d;
    } else {
      sink.Report(d);
    }
  }
  if (first_error) return *first_error;
  if (!ok) return diag::Error("the model is not valid");
  return std::nullopt;
}

namespace {
// A digest as lowercase hex digits.
std::string Hex(const unsigned char* md, unsigned int len) {
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < len; ++i) {
    out.push_back(kHex[md[i] >> 4]);
    out.push_back(kHex[md[i] & 15]);
  }
  return out;
}
}  // namespace

std::string Sha256Hex(std::string_view bytes) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_Digest(bytes.data(), bytes.size(), md, &len, EVP_sha256(), nullptr);
  return Hex(md, len);
}

namespace {
// Canonical byte stream: little-endian fixed-width integers and IEEE doubles, strings with a
// length prefix. Streamed into the digest in chunks so huge models need no second copy.
class CanonicalWriter {
 public:
  CanonicalWriter() : ctx_(EVP_MD_CTX_new()) { EVP_DigestInit_ex(ctx_, EVP_sha256(), nullptr); }
  ~CanonicalWriter() { EVP_MD_CTX_free(ctx_); }
  void U64(uint64_t v) {
    unsigned char b[8];
    for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
    Bytes(b, 8);
  }
  void F64(double v) {
    if (v == 0.0) v = 0.0;  // -0 and +0 are the same model
    uint64_t u;
    std::memcpy(&u, &v, 8);
    U64(u);
  }
  void Str(const std::string& s) {
    U64(s.size());
    Bytes(s.data(), s.size());
  }
  void Names(const std::vector<std::string>& v) {
    U64(v.size());
    for (const auto& s : v) Str(s);
  }
  void Sparse(const SparseMatrix& m) {
    U64(static_cast<uint64_t>(m.rows()));
    U64(static_cast<uint64_t>(m.cols()));
    for (int r = 0; r < m.outerSize(); ++r)
      for (SparseMatrix::InnerIterator it(m, r); it; ++it)
        if (it.value() != 0.0) {
          U64(static_cast<uint64_t>(r));
          U64(static_cast<uint64_t>(it.col()));
          F64(it.value());
        }
    U64(~0ull);
  }
  std::string Finish() {
    Flush();
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    EVP_DigestFinal_ex(ctx_, md, &len);
    return Hex(md, len);
  }

 private:
  void Bytes(const void* p, size_t n) {
    const char* c = static_cast<const char*>(p);
    buf_.append(c, n);
    if (buf_.size() >= (1u << 16)) Flush();
  }
  void Flush() {
    EVP_DigestUpdate(ctx_, buf_.data(), buf_.size());
    buf_.clear();
  }
  EVP_MD_CTX* ctx_;
  std::string buf_;
};
}  // namespace

std::string ModelHash(const Model& m) {
  CanonicalWriter w;
  w.Str("ipomdpc-model-v1");
  w.F64(m.discount);
  w.U64(m.values == Values::kCost ? 1 : 0);
  w.U64(m.horizon ? static_cast<uint64_t>(*m.horizon) + 1 : 0);
  w.Names(m.states);
  w.Names(m.actions);
  w.Names(m.observations);
  for (const auto& t : m.T) w.Sparse(t);
  for (const auto& o : m.O) w.Sparse(o);
  for (Eigen::Index s = 0; s < m.R.rows(); ++s)
    for (Eigen::Index a = 0; a < m.R.cols(); ++a) w.F64(m.R(s, a));
  for (Eigen::Index s = 0; s < m.start.size(); ++s) w.F64(m.start(s));
  return w.Finish();
}

}  // namespace ipomdpc::ir
