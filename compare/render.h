// PNG and PDF copies of SVG figures, rendered in-process by librsvg and cairo.
#pragma once

#include <string>

namespace selfright::compare {

/// Renders the SVG text to `path` as PNG at `dpi` (pixels per inch of the figure's own size).
/// Throws std::runtime_error naming the file when librsvg or cairo fails.
void RenderPng(const std::string& svg, const std::string& path, double dpi = 300.0);
/// Renders the SVG text to `path` as a one-page PDF of the figure's own size (vector).
void RenderPdf(const std::string& svg, const std::string& path);

/// "librsvg X.Y.Z, cairo A.B.C" as compiled.
std::string RenderLibraryVersions();

}  // namespace selfright::compare
