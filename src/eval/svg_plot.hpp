// A self-contained SVG figure of one evaluation, for a person to open in a browser:
//   top:    top view (x–y, equal axis scale, metres) of ground truth and the aligned estimate, with
//           start markers and a legend;
//   bottom: position error |p_gt − p_est| [m] over time [s since the first matched pose].
// Plain text generation; no dependencies.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "eval/associate.hpp"

namespace dsvio::eval {

struct SvgPlotOptions {
  std::string title;  // shown above the plots (escaped); empty: none
};

// The SVG document for aligned pairs (estimate already aligned). An empty input gives a document
// that says so.
std::string renderSvgPlot(const std::vector<PosePair>& aligned_pairs,
                          const SvgPlotOptions& options = {});

// renderSvgPlot written atomically (temp file, then rename). Fails on empty input or I/O errors.
Status writeSvgPlot(const std::filesystem::path& path, const std::vector<PosePair>& aligned_pairs,
                    const SvgPlotOptions& options = {});

}  // namespace dsvio::eval
