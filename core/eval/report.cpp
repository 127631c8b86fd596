#include "eval/report.h"

#include <cstdio>

#include "io/file_io.h"
#include "io/png.h"
#include "io/plot.h"

namespace mofa {
namespace {

std::string fmt(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

const char* metric_title(const std::string& name) {
  if (name == "mpjpe") return "MPJPE (cm)";
  if (name == "kmpjpe") return "K-MPJPE (cm)";
  if (name == "traj_err") return "Traj.err (cm)";
  if (name == "traj_err_xz") return "on the ground";
  if (name == "diversity") return "Diversity (cm)";
  if (name == "fid") return "FID";
  if (name == "fs") return "FS (cm)";
  if (name == "stance") return "Stance";
  if (name == "path_err") return "Path err (cm)";
  if (name == "js") return "JS (m/s^2)";
  if (name == "js_key") return "JS at keys";
  if (name == "js_seam") return "JS at seams";
  if (name == "js_rest") return "JS off seams";
  if (name == "fs_seam") return "FS at seams";
  if (name == "fs_rest") return "FS off seams";
  return "MF";
}

// The columns: every metric of the one-window protocol, and the seam
// metrics where some result has them (long clips only).
std::vector<std::string> columns(const std::vector<EvalResult>& results) {
  std::vector<std::string> out;
  for (const std::string& m : eval_metric_names()) {
    bool shown = m.find("seam") == std::string::npos && m.find("rest") == std::string::npos;
    for (const EvalResult& r : results)
      for (const auto& kv : r.k) shown = shown || kv.second.count(m) > 0;
    if (shown) out.push_back(m);
  }
  return out;
}

}  // namespace

std::string eval_csv(const std::vector<EvalResult>& results) {
  const std::vector<std::string> names = columns(results);
  std::string out = "method,k";
  for (const std::string& m : names) out += "," + m + "_mean," + m + "_std";
  out += "\n";
  for (const EvalResult& r : results) {
    for (const auto& [k, metrics] : r.k) {
      out += r.method + "," + std::to_string(k);
      for (const std::string& m : names) {
        auto it = metrics.find(m);
        out += it == metrics.end() ? ",," : "," + fmt(it->second.mean, 6) + "," + fmt(it->second.std, 6);
      }
      out += "\n";
    }
  }
  return out;
}

std::string eval_markdown(const std::vector<EvalResult>& results) {
  const std::vector<std::string> names = columns(results);
  std::string out = "| Method | K |";
  for (const std::string& m : names) out += std::string(" ") + metric_title(m) + " |";
  out += "\n|---|---|";
  for (size_t i = 0; i < names.size(); ++i) out += "---|";
  out += "\n";
  for (const EvalResult& r : results) {
    for (const auto& [k, metrics] : r.k) {
      out += "| " + r.method + " | " + std::to_string(k) + " |";
      for (const std::string& m : names) {
        auto it = metrics.find(m);
        const int digits = m == "js" || m == "mf" || m == "fid" ? 3 : 2;
        out += it == metrics.end() || (m == "fid" && it->second.mean < 0)
                   ? " – |"
                   : " " + fmt(it->second.mean, digits) + " ± " + fmt(it->second.std, digits) + " |";
      }
      out += "\n";
    }
  }
  return out;
}

bool write_eval_plots(const std::vector<EvalResult>& results, const std::string& stem, std::string* error) {
  static const Rgb kColours[] = {{31, 119, 180},  {214, 39, 40}, {44, 160, 44},   {255, 127, 14},
                                 {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127}};
  for (const std::string& m : columns(results)) {
    std::vector<PlotSeries> series;
    for (size_t i = 0; i < results.size(); ++i) {
      PlotSeries s;
      s.name = results[i].method;
      s.colour = kColours[i % 8];
      for (const auto& [k, metrics] : results[i].k) {
        auto it = metrics.find(m);
        if (it == metrics.end() || (m == "fid" && it->second.mean < 0)) continue;
        s.x.push_back(k);
        s.y.push_back(it->second.mean);
      }
      series.push_back(s);
    }
    PlotOptions o;
    o.log_y = false;
    o.x_label = std::string("K keyframes - ") + metric_title(m);
    const std::vector<uint8_t> rgb = render_line_plot(series, o);
    if (!write_png_rgb(stem + "-" + m + ".png", o.width, o.height, rgb, error)) return false;
  }
  return true;
}

bool read_eval_result(const std::string& path, EvalResult* out, std::string* error) {
  std::string text;
  if (!read_file(path, &text, error)) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    EvalResult r;
    r.method = j.at("method").get<std::string>();
    r.windows = j.value("windows", 0);
    r.seconds = j.value("seconds", 0.0);
    r.real_fid_floor = j.value("real_fid_floor", 0.0);
    r.reference_windows = j.value("reference_windows", 0);
    if (j.contains("real")) r.real = j["real"].get<std::map<std::string, double>>();
    r.options = j.value("options", nlohmann::json::object());
    for (const auto& [k, metrics] : j.at("k").items()) {
      for (const auto& [name, s] : metrics.items())
        r.k[std::stoi(k)][name] = {s.at("mean").get<double>(), s.at("std").get<double>()};
    }
    *out = std::move(r);
  } catch (const std::exception& e) {
    return *error = path + ": not an evaluation result: " + e.what(), false;
  }
  return true;
}

}  // namespace mofa
