// A raster (a wavelet spectrum's colours) as a PNG in a data: URI, for an SVG <image>: the
// page stays one file and opens offline, and librsvg draws it into the figure's PNG.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace vivfarm::report {

// `rgb` holds width x height pixels, 3 bytes each, the top row first. Errors: the sizes do
// not match, or cairo cannot encode it.
Expected<std::string> png_data_uri(const std::vector<std::uint8_t>& rgb, int width, int height);

}  // namespace vivfarm::report
