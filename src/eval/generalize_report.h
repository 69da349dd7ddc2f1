#pragma once
// The report of `rpr generalize` (SPEC section 7): generalize.json, generalize.csv (one row per
// train scene, eval scene, threshold and model), similarity.csv, report.md and
// plots/{generalize_heatmap, similarity}.png, written atomically into a directory
// (report/report_writer.h).

#include <string>

#include "eval/generalize.h"
#include "report/report_writer.h"

namespace rpr {

// The scene x scene tables (median e_t, median e_R, MASE t (L1), MASE R (L1) at the chosen
// threshold, AUC of median e_t) and the similarity matrix, as Markdown.
std::string generalize_markdown(const GeneralizeResult& result);

ReportFiles write_generalize_report(const std::string& dir, const GeneralizeResult& result,
                                    const std::string& config, bool plots = true);

}  // namespace rpr
