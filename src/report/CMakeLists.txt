# Report plumbing shared by every report: atomic output directories, Markdown tables, gnuplot
# figures, report.md -> report.html (cmark-gfm). Torch-free.
rpr_add_library(NAME rpr_report
  SRCS report_writer.cpp
  PUBLIC_LINK rpr_util
  PRIVATE_LINK ${RPR_CMARK_GFM_EXTENSIONS} ${RPR_CMARK_GFM})
target_include_directories(rpr_report PRIVATE ${RPR_CMARK_GFM_INCLUDE_DIR})
