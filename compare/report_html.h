// report.html: report.md as one self-contained page, figures inline, and a click on
// a map cell shows that cell's rows and the command that makes its trial view.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "results.h"

namespace selfright::compare {

/// The most rows the page embeds for its cell clicks (about 200 bytes each as JSON: 4 MB); a run
/// with more says so at the top and points to results.csv.
inline constexpr std::size_t kHtmlRowCap = 20000;

/// `markdown` is report.md; `figures` the (path, SVG text) pairs it refers to; `rows` the
/// results; `config_arg` what `selfright trial --config` needs to rebuild a cell ("" for the
/// embedded default). Markdown subset: headings, tables, lists, code blocks, paragraphs,
/// inline code, bold, links and images (an SVG image is inlined).
std::string ReportHtml(const std::string& markdown,
                       const std::vector<std::pair<std::string, std::string>>& figures,
                       const std::vector<ResultRow>& rows, const std::string& config_arg);

}  // namespace selfright::compare
