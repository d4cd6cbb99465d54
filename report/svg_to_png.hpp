// A figure's PNG: its SVG document rendered by librsvg (GNOME's SVG renderer, on cairo) and
// written by cairo. Main thread only: librsvg and fontconfig are not used from two threads.
#pragma once

#include <filesystem>
#include <string>

#include "base/expected.hpp"

namespace vivfarm::report {

// Renders `svg` at `scale` device pixels per CSS pixel (2: print resolution for a figure
// drawn at screen size) and writes it to `png`. Errors name the file and librsvg's or
// cairo's reason.
Status write_png_from_svg(const std::string& svg, const std::filesystem::path& png, double scale);

}  // namespace vivfarm::report
