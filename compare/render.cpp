// SVG to PNG and PDF with librsvg's cairo renderer; files are written under a temporary name and
// renamed, like every other file of a results folder.
#include "render.h"

#include <cairo-pdf.h>
#include <cairo.h>
#include <librsvg/rsvg.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace selfright::compare {

namespace {

/// A parsed SVG and its size in points (1/72 in), from the document's width and height.
struct Svg {
  RsvgHandle* handle = nullptr;
  double width_pt = 0, height_pt = 0;
  Svg(const std::string& text, const std::string& path) {
    GError* err = nullptr;
    handle =
        rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(text.data()), text.size(), &err);
    if (!handle) {
      const std::string why = err ? err->message : "unknown error";
      if (err) g_error_free(err);
      throw std::runtime_error("cannot parse the SVG of " + path + ": " + why);
    }
    rsvg_handle_set_dpi(handle, 72.0);  // so the intrinsic size in pixels is in points
    gdouble w = 0, h = 0;
    if (!rsvg_handle_get_intrinsic_size_in_pixels(handle, &w, &h)) {
      g_object_unref(handle);
      throw std::runtime_error("the SVG of " + path + " has no absolute size");
    }
    width_pt = w;
    height_pt = h;
  }
  ~Svg() {
    if (handle) g_object_unref(handle);
  }
  Svg(const Svg&) = delete;
  Svg& operator=(const Svg&) = delete;
  void Draw(cairo_t* cr, double w, double h, const std::string& path) const {
    const RsvgRectangle viewport{0, 0, w, h};
    GError* err = nullptr;
    if (!rsvg_handle_render_document(handle, cr, &viewport, &err)) {
      const std::string why = err ? err->message : "unknown error";
      if (err) g_error_free(err);
      throw std::runtime_error("cannot render " + path + ": " + why);
    }
  }
};

std::string TempName(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid());
}

void Commit(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
}

/// The tail both renderers share: draws the figure on `surface`, writes it to `tmp` by `write`
/// (false: it failed), frees the surface, and renames `tmp` to `path`; on any failure `tmp` is
/// removed and the error thrown, so no half-written file is left under the figure's name.
template <class Write>
void DrawAndCommit(const Svg& s, cairo_surface_t* surface, double w, double h,
                   const std::string& tmp, const std::string& path, Write write) {
  cairo_t* cr = cairo_create(surface);
  std::string error;
  try {
    s.Draw(cr, w, h, path);
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  cairo_destroy(cr);
  if (error.empty() && !write()) error = "cannot write " + tmp;
  cairo_surface_destroy(surface);
  if (!error.empty()) {
    std::remove(tmp.c_str());
    throw std::runtime_error(error);
  }
  Commit(tmp, path);
}

}  // namespace

void RenderPng(const std::string& svg, const std::string& path, double dpi) {
  const Svg s(svg, path);
  const int w = static_cast<int>(std::lround(s.width_pt / 72.0 * dpi)),
            h = static_cast<int>(std::lround(s.height_pt / 72.0 * dpi));
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  const std::string tmp = TempName(path);
  DrawAndCommit(s, surface, w, h, tmp, path, [&] {
    return cairo_surface_write_to_png(surface, tmp.c_str()) == CAIRO_STATUS_SUCCESS;
  });
}

void RenderPdf(const std::string& svg, const std::string& path) {
  const Svg s(svg, path);
  const std::string tmp = TempName(path);
  cairo_surface_t* surface = cairo_pdf_surface_create(tmp.c_str(), s.width_pt, s.height_pt);
  // Same figure, same bytes: cairo stamps the current time as the creation date unless told
  // otherwise, so a rerun (or a shard merge) would differ from the first run in that field alone.
  // The date is fixed to the Unix epoch; the run's own time is in manifest.json.
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, "1970-01-01T00:00:00Z");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "selfright");
  DrawAndCommit(s, surface, s.width_pt, s.height_pt, tmp, path, [&] {
    cairo_surface_finish(surface);
    return cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS;
  });
}

// LeakSanitizer (the sanitizer presets only): fontconfig, which librsvg and pango load for the
// figures' text, keeps its font cache for the life of the process and never frees it. Those
// allocations are not selfright's; LSan reads this hook when it is linked in, and every other
// leak is still reported.
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }

std::string RenderLibraryVersions() {
  return std::string("librsvg ") + LIBRSVG_VERSION + ", cairo " + CAIRO_VERSION_STRING;
}

}  // namespace selfright::compare
