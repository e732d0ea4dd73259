#include "sweep/runner.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "sweep/jobs.hpp"

namespace ipomdpc::sweep {
namespace detail {

std::string OutcomeLine(size_t index, const std::string& key, const Outcome& o) {
  nlohmann::ordered_json j;
  j["index"] = index;
  j["key"] = key;
  j["ok"] = o.ok;
  j["fields"] = o.fields;
  j["error"] = o.error;
  j["seconds"] = o.seconds;
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

bool ParseOutcomeLine(const std::string& line, size_t* index, std::string* key, Outcome* o) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return false;
  const auto i = j.find("index"), k = j.find("key"), ok = j.find("ok"), f = j.find("fields"), e = j.find("error"),
             s = j.find("seconds");
  if (i == j.end() || !i->is_number_unsigned() || k == j.end() || !k->is_string() || ok == j.end() ||
      !ok->is_boolean() || f == j.end() || !f->is_array() || e == j.end() || !e->is_string() || s == j.end() ||
      !s->is_number())
    return false;
  *index = i->get<size_t>();
  *key = k->get<std::string>();
  o->ok = ok->get<bool>();
  o->fields.clear();
  for (const auto& x : *f) {
    if (!x.is_string()) return false;
    o->fields.push_back(x.get<std::string>());
  }
  o->error = e->get<std::string>();
  o->seconds = s->get<double>();
  return true;
}

std::optional<size_t> Shared::Take() {
  if (stopped.load()) return std::nullopt;
  if (options.should_stop && options.should_stop()) {
    stopped.store(true);
    return std::nullopt;
  }
  const size_t k = next++;
  if (k >= pending.size()) return std::nullopt;
  return pending[k];
}

Outcome Shared::RunOne(size_t index) const {
  const auto t0 = std::chrono::steady_clock::now();
  Outcome o;
  try {
    o = job(index);
  } catch (const std::exception& e) {
    o = Outcome{false, {}, e.what(), 0};
  } catch (...) {
    o = Outcome{false, {}, "unknown exception", 0};
  }
  if (!o.ok && o.error.empty()) o.error = "failed";
  for (char& c : o.error)
    if (c == '\n' || c == '\r') c = ' ';
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

void Shared::Record(size_t index, Outcome o) {
  if (o.discard) return;
  std::lock_guard<std::mutex> lock(mu);
  if (index >= keys.size() || report.done[index]) return;  // a stray or repeated message
  if (journal && journal_error.empty()) {
    const std::string line = OutcomeLine(index, keys[index], o) + "\n";
    if (std::fwrite(line.data(), 1, line.size(), journal) != line.size() || std::fflush(journal) != 0)
      journal_error = fmt::format("cannot append to the journal '{}'", options.journal);
  }
  if (!o.ok) ++report.failed;
  ++report.ran;
  report.done[index] = true;
  report.outcomes[index] = std::move(o);
  Progress(false);
}

void Shared::Progress(bool force) {
  if (!options.progress) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_progress < std::chrono::milliseconds(500)) return;
  last_progress = now;
  size_t done = 0;
  for (bool d : report.done) done += d;
  std::fprintf(stderr, "sweep: %zu/%zu jobs done (%zu failed), %d rank%s x %d thread%s, %.1f s\n", done,
               keys.size(), report.failed, report.ranks, report.ranks == 1 ? "" : "s", report.threads,
               report.threads == 1 ? "" : "s", std::chrono::duration<double>(now - start).count());
}

void RunLocally(Shared& shared, int threads) {
  const auto work = [&shared] {
    while (auto index = shared.Take()) shared.Record(*index, shared.RunOne(*index));
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

}  // namespace detail

namespace {

constexpr const char* kJournalMagic = "ipomdpc-sweep-journal";

// Reads the journal into the report; drops (and truncates away) a last line cut short by a kill.
diag::Expected<bool> ReadJournal(const RunOptions& o, const std::vector<std::string>& keys, RunReport& r) {
  std::error_code ec;
  if (!std::filesystem::exists(o.journal, ec)) return false;
  std::ifstream in(o.journal, std::ios::binary);
  if (!in) return diag::Error(fmt::format("cannot read the journal '{}'", o.journal));
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  in.close();
  if (text.empty()) return false;
  size_t pos = 0, line_no = 0, kept = 0;
  while (pos < text.size()) {
    const size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // cut short: dropped
    const std::string line = text.substr(pos, nl - pos);
    ++line_no;
    if (line_no == 1) {
      const nlohmann::json h = nlohmann::json::parse(line, nullptr, false);
      if (h.is_discarded() || !h.is_object() || h.value(kJournalMagic, 0) != 1)
        return diag::Error(fmt::format("'{}' is not a sweep journal (remove it to start afresh)", o.journal));
      if (h.value("fingerprint", std::string()) != o.fingerprint || h.value("jobs", size_t{0}) != keys.size())
        return diag::Error(fmt::format(
            "the journal '{}' belongs to another sweep (other model, grid or settings); remove it, or write to "
            "another folder",
            o.journal));
    } else {
      size_t index = 0;
      std::string key;
      Outcome out;
      if (!detail::ParseOutcomeLine(line, &index, &key, &out))
        return diag::Error(fmt::format("{}:{}: error: malformed journal line", o.journal, line_no));
      if (index >= keys.size() || key != keys[index])
        return diag::Error(fmt::format("{}:{}: error: the journal's job {} is '{}', this sweep's is '{}'", o.journal,
                                       line_no, index, key, index < keys.size() ? keys[index] : "none"));
      if (!r.done[index]) {
        r.done[index] = true;
        ++r.resumed;
        if (!out.ok) ++r.failed;
        r.outcomes[index] = std::move(out);
      }
    }
    pos = nl + 1;
    kept = pos;
  }
  if (kept < text.size()) {
    std::filesystem::resize_file(o.journal, kept, ec);
    if (ec) return diag::Error(fmt::format("cannot truncate the journal '{}': {}", o.journal, ec.message()));
  }
  return line_no > 0;
}

// Reads the journal into the report and opens it for appending (writing its first line when new).
diag::Expected<bool> OpenJournal(const RunOptions& o, const std::vector<std::string>& keys, RunReport& r,
                                 std::FILE** out) {
  if (o.journal.empty()) return true;
  auto had = ReadJournal(o, keys, r);
  if (!had) return had.error();
  *out = std::fopen(o.journal.c_str(), "ab");
  if (!*out) return diag::Error(fmt::format("cannot write the journal '{}'", o.journal));
  if (!*had) {
    nlohmann::ordered_json h;
    h[kJournalMagic] = 1;
    h["fingerprint"] = o.fingerprint;
    h["jobs"] = keys.size();
    const std::string line = h.dump() + "\n";
    std::fwrite(line.data(), 1, line.size(), *out);
    std::fflush(*out);
  }
  return true;
}

}  // namespace

int LauncherRank() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK", "SLURM_PROCID"})
    if (const char* value = std::getenv(v)) return std::atoi(value);
  return 0;
}

bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMI_RANK", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

diag::Expected<RunReport> RunJobs(const std::vector<std::string>& keys, const JobFunction& job,
                                  const RunOptions& options) {
  RunReport report;
  report.threads = std::max(1, options.threads);
  report.outcomes.assign(keys.size(), Outcome{false, {}, "not run", 0});
  report.done.assign(keys.size(), false);
  detail::Shared shared(keys, job, options, report);
  // Under MPI only rank 0 holds the results: it alone reads and appends to the journal.
  detail::MpiWorld world;
  if (LaunchedByMpi() && BuiltWithMpi()) world = detail::StartMpi();
  report.ranks = world.ranks;
  report.root = world.rank == 0;
  std::optional<diag::Diagnostic> journal_failed;
  if (report.root) {
    if (auto opened = OpenJournal(options, keys, report, &shared.journal); !opened)
      journal_failed = opened.error();
    if (!journal_failed)  // the jobs the journal does not hold (none on an error: every rank stops)
      for (size_t i = 0; i < keys.size(); ++i)
        if (!report.done[i]) shared.pending.push_back(i);
  } else {
    report.outcomes.clear();
    report.done.clear();
  }
  if (world.ranks > 1)
    detail::RunOverMpi(shared, world, report.threads);
  else
    detail::RunLocally(shared, report.threads);
  if (shared.journal) std::fclose(shared.journal);
  if (journal_failed) return *journal_failed;
  if (!shared.journal_error.empty()) return diag::Error(shared.journal_error);
  if (report.root) {
    shared.Progress(true);
    for (bool d : report.done) report.stopped |= !d;
  }
  return report;
}

}  // namespace ipomdpc::sweep
