// report.html: a small Markdown-to-HTML pass over report.md (only what MakeReport writes) and
// a script that turns map cells into links to their numbers.
#include "report_html.h"

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "format.h"

namespace selfright::compare {

namespace {

std::string Escape(const std::string& s) { return HtmlEscape(s); }

/// Inline Markdown: `code`, **bold**, [text](link); the rest escaped.
std::string Inline(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == '\\' && i + 1 < text.size() && text[i + 1] == '|') {
      out += "|";
      i += 2;
    } else if (text[i] == '`') {
      const std::size_t e = text.find('`', i + 1);
      if (e == std::string::npos) {
        out += Escape(text.substr(i));
        break;
      }
      out += "<code>" + Escape(text.substr(i + 1, e - i - 1)) + "</code>";
      i = e + 1;
    } else if (text.compare(i, 2, "**") == 0) {
      const std::size_t e = text.find("**", i + 2);
      if (e == std::string::npos) {
        out += Escape(text.substr(i));
        break;
      }
      out += "<strong>" + Inline(text.substr(i + 2, e - i - 2)) + "</strong>";
      i = e + 2;
    } else if (text[i] == '[') {
      const std::size_t close = text.find("](", i);
      const std::size_t end = close == std::string::npos ? close : text.find(')', close);
      if (end == std::string::npos) {
        out += "[";
        ++i;
        continue;
      }
      out += "<a href=\"" + Escape(text.substr(close + 2, end - close - 2)) + "\">" +
             Inline(text.substr(i + 1, close - i - 1)) + "</a>";
      i = end + 1;
    } else {
      out += Escape(std::string(1, text[i]));
      ++i;
    }
  }
  return out;
}

std::vector<std::string> TableCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (std::size_t i = 1; i < line.size(); ++i) {  // past the leading '|'
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cur += "\\|";
      ++i;
    } else if (line[i] == '|') {
      cells.push_back(cur);
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  for (auto& c : cells) {
    const std::size_t a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
    c = a == std::string::npos ? std::string() : c.substr(a, b - a + 1);
  }
  return cells;
}

/// An SVG as an inline element: without its XML declaration.
std::string InlineSvg(std::string svg) {
  if (svg.rfind("<?xml", 0) == 0) svg = svg.substr(svg.find("?>") + 2);
  return svg;
}

constexpr const char* kScript = R"JS(
"use strict";
const errors = [];
window.addEventListener("error", (e) => errors.push(String(e.message)));
const near = (a, b) => Math.abs(a - b) < 1e-6;
function shellQuote(s) { return /^[A-Za-z0-9._\/=+-]+$/.test(s) ? s : "'" + s.replace(/'/g, "'\\''") + "'"; }
function show(fig, wing, leg) {
  const phase = parseFloat(fig.dataset.phase);
  const rows = ROWS.filter((r) => near(r.wing, wing) && near(r.leg, leg) && near(r.phase, phase));
  const panel = document.getElementById("cell");
  let h = "<b>cell: wing " + wing + " deg, leg " + leg + " deg, phase " + phase + "</b> <button onclick=\"document.getElementById('cell').style.display='none'\">close</button>";
  h += "<table><tr><th>setting</th><th>engine</th><th>attempt</th><th>variant</th><th>outcome</th><th>Eq. 22</th><th>E_cum - E_barrier (mJ)</th><th>E_collision (mJ)</th></tr>";
  for (const r of rows) h += "<tr><td>" + r.setting + "</td><td>" + r.engine + "</td><td>" + r.attempt + "</td><td>" + r.variant + "</td><td>" + r.outcome + "</td><td>" + r.predicted + "</td><td>" + (1e3 * r.margin).toFixed(3) + "</td><td>" + (1e3 * r.collision).toFixed(3) + "</td></tr>";
  h += "</table>";
  const settings = [...new Set(rows.map((r) => r.setting))];
  for (const st of settings) {
    let cmd = "selfright trial --engine all" + (CONFIG ? " --config " + shellQuote(CONFIG) : "") + " --wing-amplitude-deg " + wing + " --leg-amplitude-deg " + leg + " --phase " + phase;
    if (st) for (const kv of st.split(";")) { const [k, v] = kv.split("="); cmd += " --set " + shellQuote(k + "=" + (isNaN(Number(v)) ? '"' + v + '"' : v)); }
    cmd += " --view cell.html";
    h += "<p>view" + (st ? " (" + st + ")" : "") + ": <code>" + cmd.replace(/&/g, "&amp;").replace(/</g, "&lt;") + "</code></p>";
  }
  panel.innerHTML = h;
  panel.style.display = "block";
  panel.dataset.rows = rows.length;
}
let cells = 0;
for (const fig of document.querySelectorAll("div.figure[data-phase]")) {
  for (const c of fig.querySelectorAll("rect.cell[data-wing]")) {
    cells++;
    c.style.cursor = "pointer";
    c.addEventListener("click", () => show(fig, parseFloat(c.dataset.wing), parseFloat(c.dataset.leg)));
  }
}
document.getElementById("probe").textContent = JSON.stringify({ cells, rows: ROWS.length, errors });
)JS";

}  // namespace

namespace {

/// "![alt](src)" alone on a line: the src, else "" (no std::regex: GCC 12 warns inside it under
/// the sanitizers, and -Werror makes that an error).
std::string ImageSrc(const std::string& l) {
  if (l.rfind("![", 0) != 0) return "";
  const std::size_t mid = l.find("](");
  const std::size_t end = l.find_last_of(')');
  if (mid == std::string::npos || end == std::string::npos || end < mid) return "";
  if (l.find_first_not_of(" \t", end + 1) != std::string::npos) return "";
  return l.substr(mid + 2, end - mid - 2);
}

/// The phase of a map figure ".../phase_P.svg" or ".../sN_phase_P.svg", else "".
std::string PhaseOf(const std::string& src) {
  const std::size_t at = src.rfind("phase_");
  if (at == std::string::npos || src.size() < 4 || src.compare(src.size() - 4, 4, ".svg") != 0)
    return "";
  const std::string p = src.substr(at + 6, src.size() - 4 - at - 6);
  return !p.empty() && p.find_first_not_of("0123456789.") == std::string::npos ? p : "";
}

/// The report's markdown as HTML, line by line: headings, paragraphs, tables, lists, code and
/// each figure inline.
class MarkdownToHtml {
 public:
  explicit MarkdownToHtml(const std::vector<std::pair<std::string, std::string>>& figures) {
    // Pointers, not copies: at 100k cells the figures are tens of MiB, and the page already holds
    // them once (BENCHMARKS.md, memory).
    for (const auto& [name, svg] : figures) svg_of_.emplace(name, &svg);
  }
  void Line(const std::string& line);
  void Finish() {
    Flush();
    if (in_code) body << "</code></pre>\n";
  }
  std::stringstream body;  // in | out: its buffer is read back into the page
  std::string title = "selfright report";

 private:
  /// Closes an open paragraph, table or list.
  void Flush();
  void Figure(const std::string& src);

  std::map<std::string, const std::string*> svg_of_;
  std::vector<std::string> table, para;
  bool in_list = false, in_code = false;
};

void MarkdownToHtml::Flush() {
  if (!para.empty()) {
    std::string t;
    for (const auto& p : para) t += (t.empty() ? "" : " ") + p;
    body << "<p>" << Inline(t) << "</p>\n";
    para.clear();
  }
  if (!table.empty()) {
    body << "<table>\n";
    for (std::size_t i = 0; i < table.size(); ++i) {
      if (i == 1) continue;  // the --- row
      const char* tag = i == 0 ? "th" : "td";
      body << "<tr>";
      for (const auto& c : TableCells(table[i]))
        body << "<" << tag << ">" << Inline(c) << "</" << tag << ">";
      body << "</tr>\n";
    }
    body << "</table>\n";
    table.clear();
  }
  if (in_list) {
    body << "</ul>\n";
    in_list = false;
  }
}

void MarkdownToHtml::Figure(const std::string& src) {
  Flush();
  const auto it = svg_of_.find(src);
  const std::string phase = PhaseOf(src);
  body << "<div class=\"figure\"" << (phase.empty() ? "" : " data-phase=\"" + phase + "\"")
       << " data-src=\"" << Escape(src) << "\">"
       << (it != svg_of_.end() ? InlineSvg(*it->second)
                               : "<p>(figure " + Escape(src) + " not found)</p>")
       << "</div>\n";
}

void MarkdownToHtml::Line(const std::string& line) {
  if (line.rfind("```", 0) == 0) {
    Flush();
    body << (in_code ? "</code></pre>\n" : "<pre><code>");
    in_code = !in_code;
    return;
  }
  if (in_code) {
    body << Escape(line) << "\n";
    return;
  }
  const std::string src = ImageSrc(line);
  if (line.empty()) {
    Flush();
  } else if (line[0] == '#') {
    Flush();
    const std::size_t level = line.find_first_not_of('#');
    const std::string text = line.substr(std::min(line.size(), level + 1));
    if (level == 1 && title == "selfright report") title = text;
    body << "<h" << level << ">" << Inline(text) << "</h" << level << ">\n";
  } else if (line[0] == '|') {
    if (!para.empty() || in_list) Flush();  // a table starting: only text or a list is open
    table.push_back(line);
  } else if (!src.empty()) {
    Figure(src);
  } else if (line.rfind("- ", 0) == 0 || line.rfind("* ", 0) == 0) {
    if (!table.empty() || !para.empty()) Flush();
    if (!in_list) body << "<ul>\n";
    in_list = true;
    body << "<li>" << Inline(line.substr(2)) << "</li>\n";
  } else {
    if (!table.empty()) Flush();
    para.push_back(line);
  }
}

/// The rows as one JSON array, dumped row by row: the same text as dumping a json array of them,
/// without holding every row as a json tree at once (~0.9 KiB a row).
std::string RowsJson(const std::vector<ResultRow>& rows) {
  std::string json = "[";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ResultRow& r = rows[i];
    if (i > 0) json += ',';
    json += nlohmann::json({{"engine", r.engine},
                            {"attempt", r.attempt},
                            {"variant", r.variant},
                            {"wing", r.wing_deg},
                            {"leg", r.leg_deg},
                            {"phase", r.phase},
                            {"setting", r.setting},
                            {"outcome", r.outcome},
                            {"predicted", r.predicted},
                            {"margin", r.margin_J},
                            {"collision", r.E_collision_J}})
                .dump();
  }
  json += ']';
  for (std::size_t p = json.find("</"); p != std::string::npos; p = json.find("</", p + 3))
    json.replace(p, 2, "<\\/");
  return json;
}

}  // namespace

std::string ReportHtml(const std::string& markdown,
                       const std::vector<std::pair<std::string, std::string>>& figures,
                       const std::vector<ResultRow>& rows, const std::string& config_arg) {
  MarkdownToHtml page(figures);
  std::istringstream in(markdown);
  std::string line;
  while (std::getline(in, line)) page.Line(line);
  page.Finish();
  // Rows beyond the cap stay in results.csv: the page would otherwise carry the whole table.
  const bool embed = rows.size() <= kHtmlRowCap;
  const std::string json = embed ? RowsJson(rows) : std::string("[]");
  std::string cfg = nlohmann::json(config_arg).dump();
  std::stringstream& body = page.body;
  const std::string& title = page.title;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
    << Escape(title) << "</title>\n<style>\n"
    << "body { font: 14px sans-serif; margin: 20px auto; max-width: 1100px; color: #111; }\n"
    << "table { border-collapse: collapse; margin: 8px 0; } td, th { border: 1px solid #ccc; "
       "padding: 2px 6px; }\n"
    << "th { background: #f3f3f3; } code { background: #f5f5f5; } pre { background: #f5f5f5; "
       "padding: 6px; overflow-x: auto; }\n"
    << "div.figure { margin: 10px 0; } div.figure svg { max-width: 100%; height: auto; }\n"
    << "#cell { display: none; position: fixed; right: 12px; bottom: 12px; max-width: 760px; "
       "max-height: 60vh; overflow: auto; "
       "background: #fff; border: 1px solid #888; padding: 8px; box-shadow: 0 2px 8px #0004; "
       "}\n#probe { display: none; }\n"
    << "</style>\n</head>\n<body>\n<p><em>"
    << (embed ? std::string("Click a cell of a phase map for its numbers and the command that "
                            "draws its trials.")
              : "This run has " + std::to_string(rows.size()) +
                    " rows, more than the page embeds (" + std::to_string(kHtmlRowCap) +
                    "): read them in <a href=\"results.csv\">results.csv</a>.")
    << "</em></p>\n";
  // The body's buffer streamed, not copied out first (an empty one would set failbit, hence the
  // test).
  if (body.tellp() > 0) h << body.rdbuf();
  h << "<div id=\"cell\"></div>\n<pre id=\"probe\"></pre>\n<script>\nconst ROWS = " << json
    << ";\nconst CONFIG = " << cfg << ";\n"
    << kScript << "</script>\n</body>\n</html>\n";
  return h.str();
}

}  // namespace selfright::compare
