// The self-contained HTML report of a built shell: a 3-D view (three.js, inlined), colour by
// template, by worst contact error, by distance to the surface or by assembly step,
// per-element details on hover, the Table 1-shaped row with its fidelity and thresholds, box
// plots of the per-contact errors, and `run`'s attempts.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "voussoir/export/shell_files.h"

namespace voussoir {

/// Whether three.js was found at build time (web/node_modules); without it there is no report.
bool report_available();

/// The five-number summary of a box plot (Tukey's whiskers: the furthest values within 1.5
/// interquartile ranges of the box) and the values beyond the whiskers.
struct BoxStats {
  /// The lower whisker, quartiles, median and upper whisker.
  ///@{
  double low = 0, q1 = 0, median = 0, q3 = 0, high = 0;
  ///@}
  std::vector<double> outliers;  ///< the values beyond the whiskers
};

/// Box-plot statistics of the values (quartiles by linear interpolation, as numpy's default).
BoxStats box_stats(std::vector<double> values);

/// Fig. 10-style box plots of the per-contact C, G and O, one panel each, with the Eq. 3
/// average and maximum thresholds as dashed lines, as an SVG element.
std::string error_box_plots_svg(const ShellFiles& shell);

/// The data the report's 3-D view draws, as JSON: per template its flat-shaded triangles
/// (positions, normals), per element its template, transform and one colour per colouring
/// (`template_colour`, `error_colour`, and `distance_colour`, `course_colour`,
/// `equilibrium_colour` when the shell has them), the contacts' C, G and O, the colourings
/// as the report offers them (`colourings`: [value, label] pairs) and its legends (HTML, one
/// `data-legend` block per colouring). The studio draws it in its page.
std::string report_view_json(const ShellFiles& shell);

/// The report of the shell in `shell.dir`, with `run`'s attempts when DIR/run.json has them.
/// Throws std::runtime_error when !report_available().
std::string report_html(const ShellFiles& shell);

/// Writes DIR/report.html (atomically) and returns its path.
std::filesystem::path write_report(const std::filesystem::path& dir);

}  // namespace voussoir
