#include "sweep/model_sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "ir/model.hpp"
#include "solve/options.hpp"

namespace ipomdpc::sweep {
namespace {

constexpr int kMaxLines = 8;  // lines per value plot before it shows the mean and range instead

std::string Num(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : std::string("nan"); }
std::string Num(const std::optional<double>& v) { return v ? Num(*v) : std::string(); }

// A diagnostic on one line: "file:line:col: error: message" (Render's first line).
std::string OneLine(const diag::Diagnostic& d) {
  std::string s = diag::Render(d);
  const size_t nl = s.find('\n');
  if (nl != std::string::npos) s.resize(nl);
  return s;
}

// The fields a point's job returns, after the grid's values and before timings.
const std::vector<std::string> kResultColumns{"status",     "error",       "states",     "actions",
                                              "observations", "solver",    "complete",   "nodes",
                                              "certified_value", "lower",  "upper",      "sim_mean",
                                              "sim_ci_low", "sim_ci_high"};
enum Column { kStatus, kError, kStates, kActions, kObs, kSolver, kComplete, kNodes, kValue, kLower, kUpper,
              kSimMean, kSimLow, kSimHigh };

Outcome RunPoint(const ModelSweepOptions& o, size_t point) {
  pipeline::LoadOptions load = o.load;
  const std::vector<std::string> values = o.grid.Values(point);
  for (size_t k = 0; k < values.size(); ++k) load.defines.emplace_back(o.grid.dims[k].name, values[k]);
  diag::Sink sink;
  auto model = pipeline::LoadModel(o.model_path, load, sink);
  if (!model) return Outcome{false, {}, OneLine(model.error()), 0};
  for (const diag::Diagnostic& d : sink.diagnostics())
    if (d.severity == diag::Severity::kError) return Outcome{false, {}, OneLine(d), 0};
  auto run = pipeline::Run(*model, o.run);
  if (!run) return Outcome{false, {}, OneLine(run.error()), 0};
  if (run->cut == pipeline::Cut::kInterrupt) {
    Outcome cut;
    cut.discard = true;
    return cut;
  }
  std::vector<std::string> f(kResultColumns.size());
  f[kStatus] = "ok";
  f[kStates] = std::to_string(model->num_states());
  f[kActions] = std::to_string(model->num_actions());
  f[kObs] = std::to_string(model->num_observations());
  f[kSolver] = run->solver;
  f[kComplete] = run->complete ? "yes" : "time-limit";
  f[kLower] = Num(run->solved.stats.lower);
  f[kUpper] = Num(run->solved.stats.upper);
  if (run->certified) {
    const policy::Certified& c = *run->certified;
    f[kNodes] = std::to_string(c.graph.num_nodes());
    if (c.certified_value) f[kValue] = Num(*c.certified_value);
    if (o.sim.runs > 0 && c.graph.num_nodes() > 0) {
      policy::SimulateOptions sim = o.sim;
      sim.threads = 1;
      auto s = policy::Simulate(*model, c.graph, sim);
      if (!s) return Outcome{false, {}, OneLine(s.error()), 0};
      f[kSimMean] = Num(s->mean);
      f[kSimLow] = Num(s->ci_low);
      f[kSimHigh] = Num(s->ci_high);
    }
  }
  return Outcome{true, std::move(f), {}, 0};
}

double CellValue(const std::string& s) { return s.empty() ? NAN : std::strtod(s.c_str(), nullptr); }

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  if (auto e = diag::WriteFileAtomically(dir + "/" + name, text)) return e->message;
  return {};
}

// Tic labels "(\"a\" 0, \"b\" 1)" for a dimension's values at index coordinates.
std::string Tics(const Dimension& d) {
  std::string t = "(";
  for (size_t i = 0; i < d.values.size(); ++i) t += fmt::format("{}\"{}\" {}", i ? ", " : "", d.values[i], i);
  return t + ")";
}

std::string Terminals(const std::string& base, const std::string& body) {
  return "set terminal pngcairo size 760,480 font 'Sans,10' noenhanced\nset output '" + base + ".png'\n" + body +
         "set terminal svg size 760,480 font 'Sans,10' noenhanced\nset output '" + base + ".svg'\n" + body;
}

// The plots: their .dat and .gp files; returns the gnuplot scripts written.
std::vector<std::string> WritePlots(const ModelSweepOptions& o, const ModelSweepReport& r, std::string* error) {
  std::vector<std::string> scripts;
  const Grid& g = o.grid;
  const size_t nd = g.dims.size(), base = nd;  // result columns start after the grid's
  const auto cell = [&](size_t point, Column c) { return CellValue(r.rows[point][base + c]); };
  for (size_t p = 0; p < nd; ++p) {
    const Dimension& dim = g.dims[p];
    // Points grouped by the values of the other dimensions.
    std::map<std::string, std::vector<size_t>> groups;  // other key -> point per value of p
    std::vector<std::string> order;
    for (size_t i = 0; i < g.size(); ++i) {
      const std::vector<std::string> v = g.Values(i);
      std::string other;
      for (size_t k = 0; k < nd; ++k)
        if (k != p) other += (other.empty() ? "" : " ") + g.dims[k].name + "=" + v[k];
      if (!groups.count(other)) order.push_back(other);
      groups[other].push_back(i);
    }
    for (const char* what : {"value", "nodes"}) {
      const bool value = std::string(what) == "value";
      std::string dat = fmt::format("# {} over {}: index, {}, ", what, dim.name, dim.name);
      std::string plot;
      const std::string stem = fmt::format("fig_{}_{}", what, dim.name);
      if (order.size() <= static_cast<size_t>(kMaxLines)) {
        dat += value ? "certified value, simulated mean, 95% low, 95% high; one block per line\n"
                     : "nodes; one block per line\n";
        for (size_t b = 0; b < order.size(); ++b) {
          dat += fmt::format("# {}\n", order[b].empty() ? "all" : order[b]);
          const std::vector<size_t>& pts = groups[order[b]];
          for (size_t j = 0; j < pts.size(); ++j) {
            dat += fmt::format("{} \"{}\"", j, dim.values[j]);
            if (value)
              dat += fmt::format(" {} {} {} {}\n", Num(cell(pts[j], kValue)), Num(cell(pts[j], kSimMean)),
                                 Num(cell(pts[j], kSimLow)), Num(cell(pts[j], kSimHigh)));
            else
              dat += fmt::format(" {}\n", Num(cell(pts[j], kNodes)));
          }
          dat += "\n\n";
          const std::string title = order[b].empty() ? std::string(value ? "certified" : "nodes") : order[b];
          plot += fmt::format("{}'{}.dat' index {} using 1:3 with linespoints lw 2 pt 7 lc {} title '{}'", b ? ", " : "",
                              stem, b, b + 1, value && order[b].empty() ? "certified value" : title);
          if (value && o.sim.runs > 0)
            plot += fmt::format(", '{}.dat' index {} using 1:4:5:6 with yerrorbars pt 6 lc {} title '{}'", stem, b,
                                b + 1, order[b].empty() ? "simulated (95% CI)" : "simulated, " + order[b]);
        }
      } else {
        dat += fmt::format("mean, min, max over the {} points of the other parameters\n", order.size());
        for (size_t j = 0; j < dim.values.size(); ++j) {
          double sum = 0, lo = INFINITY, hi = -INFINITY;
          int n = 0;
          for (const std::string& k : order) {
            const double v = cell(groups[k][j], value ? kValue : kNodes);
            if (!std::isfinite(v)) continue;
            sum += v;
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            ++n;
          }
          dat += fmt::format("{} \"{}\" {} {} {}\n", j, dim.values[j], n ? Num(sum / n) : "nan", n ? Num(lo) : "nan",
                             n ? Num(hi) : "nan");
        }
        plot = fmt::format("'{}.dat' using 1:3:4:5 with yerrorlines lw 2 pt 7 title 'mean (min to max) over the other "
                           "parameters'",
                           stem);
      }
      if (auto e = Write(o.out_dir, stem + ".dat", dat); !e.empty()) *error = e;
      const std::string body =
          fmt::format("set title '{}: {} over {}'\nset xlabel '{}'\nset ylabel '{}'\nset xtics {}\n"
                      "set offsets 0.2, 0.2, 0, 0\nset key outside right top\nset grid\nplot {}\n",
                      r.model_name, value ? "certified value" : "policy graph nodes", dim.name, dim.name,
                      value ? "value at the start belief" : "nodes (minimized)", Tics(dim), plot);
      if (auto e = Write(o.out_dir, stem + ".gp", Terminals(stem, body)); !e.empty()) *error = e;
      scripts.push_back(stem);
    }
  }
  if (nd >= 2) {
    // Certified value over the first two dimensions, one map per point of the others.
    const Dimension &x = g.dims[0], &y = g.dims[1];
    const size_t per_map = x.values.size() * y.values.size(), maps = g.size() / per_map;
    for (size_t m = 0; m < std::min<size_t>(maps, kMaxHeatMaps); ++m) {
      std::string rest;
      {
        const std::vector<std::string> v = g.Values(m);  // the others vary fastest
        for (size_t k = 2; k < nd; ++k) rest += (rest.empty() ? "" : " ") + g.dims[k].name + "=" + v[k];
      }
      const std::string stem =
          maps == 1 ? fmt::format("fig_heatmap_{}_{}", x.name, y.name) : fmt::format("fig_heatmap_{}_{}_{}", x.name, y.name, m + 1);
      std::string dat = fmt::format("# certified value: {} index, {} index, value{}\n", x.name, y.name,
                                    rest.empty() ? "" : "; " + rest);
      for (size_t yi = 0; yi < y.values.size(); ++yi) {
        for (size_t xi = 0; xi < x.values.size(); ++xi) {
          const size_t point = (xi * y.values.size() + yi) * maps + m;
          dat += fmt::format("{} {} {}\n", xi, yi, Num(cell(point, kValue)));
        }
        dat += "\n";
      }
      if (auto e = Write(o.out_dir, stem + ".dat", dat); !e.empty()) *error = e;
      const std::string body = fmt::format(
          "set title '{}: certified value{}'\nset xlabel '{}'\nset ylabel '{}'\nset xtics {}\nset ytics {}\n"
          "set xrange [-0.5:{}]\nset yrange [-0.5:{}]\nset palette rgbformulae 33,13,10\nset cblabel 'value'\n"
          "plot '{}.dat' using 1:2:3 with image notitle, '{}.dat' using 1:2:(sprintf('%.3g', $3)) with labels "
          "notitle\n",
          r.model_name, rest.empty() ? "" : " (" + rest + ")", x.name, y.name, Tics(x), Tics(y), x.values.size() - 0.5,
          y.values.size() - 0.5, stem, stem);
      if (auto e = Write(o.out_dir, stem + ".gp", Terminals(stem, body)); !e.empty()) *error = e;
      scripts.push_back(stem);
    }
  }
  return scripts;
}

}  // namespace

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string SweepFingerprint(const ModelSweepOptions& o) {
  std::string id = "ipomdpc sweep v1\n";
  {
    std::ifstream in(o.model_path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    id += "model " + ir::Sha256Hex(ss.str()) + "\n";
  }
  for (const auto& [name, value] : o.load.defines) id += "define " + name + "=" + value + "\n";
  for (const Dimension& d : o.grid.dims) {
    id += "dimension " + d.name;
    for (const std::string& v : d.values) id += " " + v;
    id += "\n";
  }
  id += "solver " + o.run.solver.solver + "\n" + solve::CanonicalSettings(o.run.solver);
  id += fmt::format("\ntime-limit {}\nmerge {} {}\nsimulate {} {} {}\ntolerance {} renormalize {}\n",
                    o.run.solver.time_limit ? Num(*o.run.solver.time_limit) : "none",
                    o.run.merge_tolerance ? Num(*o.run.merge_tolerance) : "none", o.run.merge_within_gap, o.sim.runs,
                    o.sim.steps, o.sim.seed, Num(o.load.tolerance), o.load.renormalize);
  return ir::Sha256Hex(id);
}

diag::Expected<ModelSweepReport> RunModelSweep(const ModelSweepOptions& o) {
  ModelSweepReport r;
  r.model_name = std::filesystem::path(o.model_path).stem().string();
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) return diag::Error(fmt::format("cannot create the output folder '{}': {}", o.out_dir, ec.message()));
  RunOptions ro = o.runner;
  ro.journal = o.out_dir + "/journal.jsonl";
  ro.fingerprint = SweepFingerprint(o);
  const std::vector<std::string> keys = o.grid.Keys();
  auto run = RunJobs(keys, [&o](size_t i) { return RunPoint(o, i); }, ro);
  if (!run) return run.error();
  r.run = std::move(*run);
  if (!r.run.root || r.run.stopped) return r;

  for (const Dimension& d : o.grid.dims) r.header.push_back(d.name);
  r.header.insert(r.header.end(), kResultColumns.begin(), kResultColumns.end());
  std::string csv, timings = "point,seconds\n";
  for (size_t c = 0; c < r.header.size(); ++c) csv += (c ? "," : "") + CsvField(r.header[c]);
  csv += "\n";
  for (size_t i = 0; i < keys.size(); ++i) {
    std::vector<std::string> row = o.grid.Values(i);
    const Outcome& out = r.run.outcomes[i];
    std::vector<std::string> f = out.fields;
    if (!out.ok || f.size() != kResultColumns.size()) {
      f.assign(kResultColumns.size(), "");
      f[kStatus] = "error";
      f[kError] = out.ok ? "malformed result" : out.error;
    }
    if (f[kComplete] == "time-limit") ++r.cut;
    row.insert(row.end(), f.begin(), f.end());
    for (size_t c = 0; c < row.size(); ++c) csv += (c ? "," : "") + CsvField(row[c]);
    csv += "\n";
    timings += fmt::format("{},{:.3f}\n", i, out.seconds);
    r.rows.push_back(std::move(row));
  }
  if (auto e = diag::WriteFileAtomically(o.out_dir + "/sweep.csv", csv)) return *e;
  if (auto e = diag::WriteFileAtomically(o.out_dir + "/timings.csv", timings)) return *e;
  std::string error;
  const std::vector<std::string> scripts = WritePlots(o, r, &error);
  if (!error.empty()) return diag::Error(error);
  if (o.plots) {
    for (const std::string& s : scripts) {
      const std::string cmd = fmt::format("cd '{}' && gnuplot '{}.gp' > '{}.gnuplot.log' 2>&1", o.out_dir, s, s);
      if (std::system(cmd.c_str()) != 0) {
        r.plots_ok = false;
        r.plot_error = fmt::format("gnuplot failed on {}/{}.gp (see {}.gnuplot.log)", o.out_dir, s, s);
        break;
      }
      std::filesystem::remove(o.out_dir + "/" + s + ".gnuplot.log", ec);
    }
  }
  return r;
}

}  // namespace ipomdpc::sweep
