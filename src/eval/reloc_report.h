#pragma once
// The report of `rpr reloc` (SPEC section 7): reloc.json, reloc_summary.csv, queries.csv (one
// row per query), report.md and plots/{reloc_errors, reloc_overlap}.png, written atomically into
// a directory (report/report_writer.h).

#include <string>
#include <utility>
#include <vector>

#include "eval/relocalization.h"
#include "report/report_writer.h"

namespace rpr {

struct RelocReportInfo {
  std::string scene;
  std::string config;
  std::string checkpoint;
  std::string naive_source;                 // "" when no naive model was evaluated
  std::string fusion;                       // fusion method of k > 1
  std::string retrieval_method;             // exact | faiss_ivf
  std::vector<std::string> missing_images;  // skipped frames
  bool plots = true;
};

// The summary table (one row per estimate: retrieval only, top-1, fused, naive) as Markdown.
std::string reloc_summary_markdown(const RelocResult& result,
                                   const std::vector<std::pair<double, double>>& thresholds);

// map_names / query_names: the frames' names.
ReportFiles write_reloc_report(const std::string& dir, const RelocResult& result,
                               const RelocOptions& options,
                               const std::vector<std::string>& map_names,
                               const std::vector<std::string>& query_names,
                               const RelocReportInfo& info);

}  // namespace rpr
