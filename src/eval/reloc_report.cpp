#include "eval/reloc_report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "data/pose_codec.h"
#include "data/pose_file.h"
#include "metrics/metrics.h"
#include "metrics/sweep.h"
#include "util/error.h"
#include "util/files.h"
#include "util/gnuplot.h"
#include "util/text.h"

namespace rpr {

namespace {

struct Estimate {
  std::string key;
  std::string label;
  const RelocSummary* summary;
  Rigid3 RelocQuery::*pose;
};

std::vector<Estimate> estimates(const RelocResult& r) {
  std::vector<Estimate> out = {
      {"retrieval", "retrieval only (anchor pose)", &r.retrieval, &RelocQuery::retrieval},
      {"top1", "model, top-1 anchor", &r.top1, &RelocQuery::top1}};
  if (r.k > 1)
    out.push_back({"fused", str_cat("model, fused top-", r.k), &r.fused, &RelocQuery::fused});
  if (r.has_naive)
    out.push_back({"naive", "naive model, top-1 anchor", &r.naive, &RelocQuery::naive});
  return out;
}

nlohmann::json summary_json(const RelocSummary& s,
                            const std::vector<std::pair<double, double>>& thresholds) {
  nlohmann::json j = {{"count", s.count},
                      {"median_t", number_json(s.median_t)},
                      {"mean_t", number_json(s.mean_t)},
                      {"median_r", number_json(s.median_r)},
                      {"mean_r", number_json(s.mean_r)}};
  for (size_t i = 0; i < thresholds.size() && i < s.within.size(); ++i) {
    j["within_" + within_key(thresholds[i].first, thresholds[i].second)] = number_json(s.within[i]);
  }
  return j;
}

std::string pose_csv(const Rigid3& pose) {
  double values[kPoseValues];
  encode_pose(pose, values);
  std::string out;
  for (int k = 0; k < kPoseValues; ++k) out += (k ? "," : "") + csv_number(values[k]);
  return out;
}

nlohmann::json reloc_json(const RelocResult& result, const RelocOptions& options,
                          const std::vector<std::string>& map_names, const RelocReportInfo& info) {
  const std::vector<Estimate> list = estimates(result);
  nlohmann::json json;
  json["scene"] = info.scene;
  json["config"] = info.config;
  json["checkpoint"] = info.checkpoint;
  json["naive"] = info.naive_source;
  json["k"] = result.k;
  json["fusion"] = info.fusion;
  json["retrieval_method"] = info.retrieval_method;
  json["map_images"] = map_names.size();
  json["queries"] = result.queries.size();
  json["missing_images"] = info.missing_images;
  for (const Estimate& e : list)
    json["summary"][e.key] = summary_json(*e.summary, options.thresholds);
  json["anchor_overlap"] = {{"median", number_json(result.median_anchor_overlap)},
                            {"mean", number_json(result.mean_anchor_overlap)},
                            {"overlapping_fraction", number_json(result.overlapping_fraction)},
                            {"median_best", number_json(result.median_best_overlap)}};
  return json;
}

std::string summary_csv_text(const RelocResult& result, const RelocOptions& options) {
  const std::vector<Estimate> list = estimates(result);
  std::ostringstream summary_csv;
  summary_csv << "estimate,queries,median_t,median_r,mean_t,mean_r";
  for (const auto& [m, d] : options.thresholds) summary_csv << ",within_" << within_key(m, d);
  summary_csv << '\n';
  for (const Estimate& e : list) {
    const RelocSummary& s = *e.summary;
    summary_csv << e.key << ',' << s.count << ',' << csv_number(s.median_t) << ','
                << csv_number(s.median_r) << ',' << csv_number(s.mean_t) << ','
                << csv_number(s.mean_r);
    for (size_t i = 0; i < options.thresholds.size(); ++i) {
      summary_csv << ',' << csv_number(i < s.within.size() ? s.within[i] : NAN);
    }
    summary_csv << '\n';
  }
  return summary_csv.str();
}

// queries.csv, streamed (one row per query can be large).
std::string write_queries_csv(const std::string& dir, const RelocResult& result,
                              const std::vector<std::string>& map_names,
                              const std::vector<std::string>& query_names) {
  const std::vector<Estimate> list = estimates(result);
  AtomicFile file(join_path(dir, "queries.csv"), false);
  std::ostream& out = file.stream();
  out << "query,query_name,anchor,anchor_name,similarity,anchor_overlap,best_overlap,anchors_"
         "topk";
  for (const char* p : {"true", "retrieval", "top1", "fused", "naive"}) {
    for (const char* c : kPoseValueNames) out << ',' << p << '_' << c;
  }
  for (const Estimate& e : list) out << ',' << e.key << "_e_t," << e.key << "_e_r";
  out << '\n';
  for (const RelocQuery& q : result.queries) {
    std::string topk;
    for (size_t j = 0; j < q.anchors.size(); ++j)
      topk += (j ? " " : "") + std::to_string(q.anchors[j]);
    out << q.query << ',' << csv_field(q.query < query_names.size() ? query_names[q.query] : "")
        << ',' << q.anchors.front() << ','
        << csv_field(q.anchors.front() < map_names.size() ? map_names[q.anchors.front()] : "")
        << ',' << csv_number(q.similarity.front()) << ',' << csv_number(q.anchor_overlap) << ','
        << csv_number(q.best_overlap) << ',' << topk << ',' << pose_csv(q.truth) << ','
        << pose_csv(q.retrieval) << ',' << pose_csv(q.top1) << ',' << pose_csv(q.fused) << ','
        << (result.has_naive ? pose_csv(q.naive) : std::string(",,,,,,"));
    for (const Estimate& e : list) {
      out << ',' << csv_number(translation_error(q.truth, q.*e.pose)) << ','
          << csv_number(rotation_error_deg(q.truth, q.*e.pose));
    }
    out << '\n';
  }
  file.commit();
  return join_path(dir, "queries.csv");
}

struct RelocFigures {
  std::string errors;   // cumulative error distributions
  std::string overlap;  // true overlap of the retrieved anchors
};

std::string draw_error_cdfs(ReportWriter& writer, const RelocResult& result,
                            const std::vector<std::string>& map_names) {
  const std::vector<Estimate> list = estimates(result);
  // Error CDFs: sorted errors of each estimate.
  std::ostringstream cdf;
  cdf << "# fraction";
  for (const Estimate& e : list) cdf << ' ' << e.key << "_e_t " << e.key << "_e_r";
  cdf << '\n';
  const size_t n = result.queries.size();
  std::vector<std::vector<double>> columns;
  for (const Estimate& e : list) {
    std::vector<double> et, er;
    for (const RelocQuery& q : result.queries) {
      et.push_back(std::max(1e-4, translation_error(q.truth, q.*e.pose)));
      er.push_back(std::max(1e-3, rotation_error_deg(q.truth, q.*e.pose)));
    }
    std::sort(et.begin(), et.end());
    std::sort(er.begin(), er.end());
    columns.push_back(et);
    columns.push_back(er);
  }
  for (size_t i = 0; i < n; ++i) {
    cdf << dat_number(static_cast<double>(i + 1) / n);
    for (const auto& c : columns) cdf << ' ' << dat_number(c[i]);
    cdf << '\n';
  }
  writer.write_plot_data("reloc_cdf.dat", cdf.str());
  const char* colours[] = {"#707070", kModelColour, "#2a7f3f", kNaiveColour};
  std::ostringstream s;
  s << gnuplot_terminal(1400, 600) << "set output 'reloc_errors.png'\n"
    << "set multiplot layout 1,2 title "
    << gnuplot_quote(str_cat("Relocalization of ", n, " queries against ", map_names.size(),
                             " map images: cumulative error distribution"))
    << "\nset grid\nset logscale x\nset key below\nset ylabel 'fraction of queries'\n"
    << "set yrange [0:1]\n";
  for (int which = 0; which < 2; ++which) {
    s << "set title '" << (which == 0 ? "position error" : "orientation error") << "'\n"
      << "set xlabel '" << (which == 0 ? "e_t (m)" : "e_R (deg)") << "'\nplot ";
    for (size_t e = 0; e < list.size(); ++e) {
      s << (e ? ", " : "") << "'reloc_cdf.dat' using " << 2 + 2 * e + which
        << ":1 with lines lw 2 lc rgb '" << colours[e % 4] << "' title "
        << gnuplot_quote(list[e].label);
    }
    s << "\n";
  }
  s << "unset multiplot\n";
  return writer.figure("reloc_errors", s.str());
}

std::string draw_anchor_overlap(ReportWriter& writer, const RelocResult& result) {
  std::ostringstream ov;
  ov << "# anchor_overlap best_overlap top1_e_t\n";
  for (const RelocQuery& q : result.queries) {
    ov << dat_number(q.anchor_overlap) << ' ' << dat_number(q.best_overlap) << ' '
       << dat_number(std::max(1e-4, translation_error(q.truth, q.top1))) << '\n';
  }
  writer.write_plot_data("reloc_overlap.dat", ov.str());
  std::ostringstream o;
  o << gnuplot_terminal(1400, 600) << "set output 'reloc_overlap.png'\n"
    << "set datafile missing 'NaN'\nset multiplot layout 1,2 title 'True frustum overlap of the "
       "retrieved anchors'\nset grid\n"
    << "set title 'overlap of the top-1 anchor vs the best map frame'\nset xlabel 'overlap "
       "score'\n"
    << "set ylabel 'queries'\nset xrange [-0.05:1.05]\nset style fill solid 0.6 border -1\n"
    << "bin(x) = x <= 0 ? -0.025 : 0.05 + 0.1 * floor(x * 10 >= 10 ? 9 : x * 10)\n"
    << "set boxwidth 0.045\nset key top left\n"
    << "plot 'reloc_overlap.dat' using (bin($1) - 0.0225):(1) smooth frequency with boxes lc rgb "
       "'"
    << kModelColour << "' title 'retrieved (0 = no overlap)', "
    << "'reloc_overlap.dat' using (bin($2) + 0.0225):(1) smooth frequency with boxes lc rgb "
       "'#2a7f3f' "
       "title 'best possible'\n"
    << "set title 'top-1 position error vs anchor overlap'\nset xlabel 'overlap of the retrieved "
       "anchor'\n"
    << "set ylabel 'e_t (m)'\nset logscale y\nunset key\n"
    << "plot 'reloc_overlap.dat' using 1:3 with points pt 7 ps 0.8 lc rgb '#801f5fa8'\n"
    << "unset multiplot\n";
  return writer.figure("reloc_overlap", o.str());
}

std::string reloc_markdown(const RelocResult& result, const RelocOptions& options,
                           const std::vector<std::string>& map_names, const RelocReportInfo& info,
                           const RelocFigures& figures) {
  std::ostringstream md;
  md << "# Relocalization" << (info.scene.empty() ? "" : ": " + info.scene) << "\n\n"
     << "- checkpoint: `" << info.checkpoint << "`\n"
     << "- map: " << map_names.size() << " train images; queries: " << result.queries.size()
     << " test images\n"
     << "- retrieval: " << info.retrieval_method << " cosine similarity, k = " << result.k;
  if (result.k > 1) md << ", fusion " << info.fusion;
  md << "\n- world_from_query = world_from_anchor * anchor_from_query (SPEC section 2)\n";
  if (!info.naive_source.empty()) md << "- naive model: " << info.naive_source << "\n";
  if (!info.missing_images.empty()) {
    md << "- " << info.missing_images.size()
       << " frames skipped: no image on disk (missing_images.txt)\n";
  }
  md << "- config: " << (info.config.empty() ? "built-in defaults" : "`" + info.config + "`")
     << "\n\n";
  md << "## Absolute pose errors\n\n" << reloc_summary_markdown(result, options.thresholds) << "\n";
  md << markdown_image("error distributions", figures.errors);
  md << "## Retrieved anchors\n\n"
     << "| median overlap | mean overlap | queries whose anchor overlaps | median best possible "
        "overlap |\n"
     << "|---:|---:|---:|---:|\n| " << format_metric(result.median_anchor_overlap) << " | "
     << format_metric(result.mean_anchor_overlap) << " | "
     << fraction_text(result.overlapping_fraction) << " | "
     << format_metric(result.median_best_overlap) << " |\n\n";
  md << markdown_image("anchor overlap", figures.overlap);
  md << "## Files\n\n- `reloc.json`, `reloc_summary.csv`: the tables above\n"
     << "- `queries.csv`: one row per query: retrieved anchor(s), similarity, true overlap, the "
        "poses (world_from_query, t and q (w, x, y, z)) and errors of every estimate\n"
     << "- `poses.txt` (the model's estimates), `poses_retrieval.txt` (the top-1 anchors' poses): "
        "absolute pose files, `name qw qx qy qz tx ty tz` world-to-camera, for `rpr score`\n"
     << "- `plots/`: figures with their gnuplot data and scripts\n";
  return md.str();
}

}  // namespace

std::string reloc_summary_markdown(const RelocResult& result,
                                   const std::vector<std::pair<double, double>>& thresholds) {
  std::ostringstream out;
  out << "| estimate | queries | median e_t (m) | median e_R (deg) | mean e_t (m) | mean e_R (deg)";
  for (const auto& [m, d] : thresholds) out << " | within " << m << " m, " << d << " deg";
  out << " |\n|---|---:|---:|---:|---:|---:";
  for (size_t i = 0; i < thresholds.size(); ++i) out << "|---:";
  out << "|\n";
  for (const Estimate& e : estimates(result)) {
    const RelocSummary& s = *e.summary;
    out << "| " << e.label << " | " << s.count << " | " << format_metric(s.median_t) << " | "
        << format_metric(s.median_r) << " | " << format_metric(s.mean_t) << " | "
        << format_metric(s.mean_r);
    for (size_t i = 0; i < thresholds.size(); ++i) {
      out << " | " << fraction_text(i < s.within.size() ? s.within[i] : NAN);
    }
    out << " |\n";
  }
  return out.str();
}

ReportFiles write_reloc_report(const std::string& dir, const RelocResult& result,
                               const RelocOptions& options,
                               const std::vector<std::string>& map_names,
                               const std::vector<std::string>& query_names,
                               const RelocReportInfo& info) {
  ReportWriter writer(dir, info.plots);
  writer.write("reloc.json", reloc_json(result, options, map_names, info).dump(1) + "\n");
  writer.write("reloc_summary.csv", summary_csv_text(result, options));
  writer.add_file(write_queries_csv(dir, result, map_names, query_names));
  // The estimates as absolute pose files (world-to-camera, data/pose_file.h) for rpr score.
  std::vector<std::string> names;
  std::vector<Rigid3> estimated, retrieved;
  for (const RelocQuery& q : result.queries) {
    names.push_back(q.query < query_names.size() ? query_names[q.query] : std::to_string(q.query));
    estimated.push_back(q.fused.inverse());
    retrieved.push_back(q.retrieval.inverse());
  }
  write_absolute_pose_file(join_path(dir, "poses.txt"), names, estimated,
                           str_cat("rpr reloc estimates (", result.k > 1 ? "fused top-k" : "top-1",
                                   ") of ", info.checkpoint));
  writer.add_file(join_path(dir, "poses.txt"));
  write_absolute_pose_file(join_path(dir, "poses_retrieval.txt"), names, retrieved,
                           "rpr reloc, retrieval only: the top-1 anchor's pose");
  writer.add_file(join_path(dir, "poses_retrieval.txt"));
  RelocFigures figures;
  if (writer.plots() && !result.queries.empty()) {
    figures.errors = draw_error_cdfs(writer, result, map_names);
    figures.overlap = draw_anchor_overlap(writer, result);
  }
  return writer.finish(reloc_markdown(result, options, map_names, info, figures),
                       info.missing_images);
}

}  // namespace rpr
