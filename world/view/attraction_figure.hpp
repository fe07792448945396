#pragma once

// attraction_times.png: the paper's Fig. 8(c) and 8(d) for the simulated tank, drawn with
// MRPT's CImage. Part of the renderer plugin (world/view/renderer.hpp).

#include "world/tank/attraction_result.hpp"

#include <string>
#include <vector>

namespace swarmbuild {

/// Renderer::writeAttractionFigure: Fig. 8(c), a histogram of attraction times per
/// configuration (1 s bins, with the fitted exponential's expected counts), and Fig. 8(d), the
/// means with their standard errors, side by side. Throws Error naming the path if it cannot
/// be written.
void writeAttractionFigure(const std::string& path,
                           const std::vector<tank::AttractionResult>& results, double cap);

}  // namespace swarmbuild
