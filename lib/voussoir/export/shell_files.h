// A built shell as `voussoir build` and `run` write it (build.json, templates/, M′), read back
// for the exports: glTF, fabrication sheets, the report.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "voussoir/mesh/poly_mesh.h"
#include "voussoir/metrics/error_summary.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/optimize/fidelity.h"

namespace voussoir {

/// One template: its shape in its canonical frame and how many elements use it.
struct TemplateShape {
  int id = 0;     ///< its number
  int count = 0;  ///< the elements that use it
  /// An element of M′ that is a placed copy of it.
  int reference_element = 0;
  /// Its volume (build.json; model units cubed).
  double volume = 0;
  /// Its shape in its canonical frame.
  PolyMesh mesh;
};

/// One element of M′: the template it is a copy of and where.
struct PlacedElement {
  int element = 0;      ///< its index in M′
  int template_id = 0;  ///< the template it is a copy of
  /// Template frame -> the element, a row-major 4 x 4 rigid transform.
  std::array<double, 16> transform{};
};

/// What the exports need of a build output directory.
struct ShellFiles {
  /// The directory.
  std::filesystem::path dir;
  /// N (elements), K_E, K_D and K_F.
  ///@{
  int n = 0, ke = 0, kd = 0, kf = 0;
  ///@}
  /// The definition of the metrics that measured it (MetricDefinition's name).
  std::string definition;
  /// The templates, by number.
  std::vector<TemplateShape> templates;
  std::vector<PlacedElement> elements;  ///< in element order
  /// The errors of M′.
  ErrorSummary errors;
  /// The thresholds of Eq. 3.
  Thresholds thresholds;
  /// Each contact's errors.
  std::vector<ContactMetrics> contacts;
  /// Per element, its worst contact: the largest ratio of a contact's C, G or O to its Eq. 3
  /// maximum (C_max, G_max, O_max), over the element's contacts; 0 without contacts.
  std::vector<double> worst_ratio;
  /// The base mesh's distance to the surface and planarity (build.json's, written by `run` and
  /// `build --surface`), with every element's distance (its base face's farthest corner);
  /// absent when the build did not know the surface.
  std::optional<Fidelity> fidelity;
};

/// Reads DIR/build.json and the template OBJ files it names. Throws InputError naming the
/// file for a missing or malformed one.
ShellFiles read_shell_files(const std::filesystem::path& dir);

/// A template's vertices placed by an element's transform.
Vec3 place(const std::array<double, 16>& transform, Vec3 p);

/// The Table 1-shaped line of the shell: N, K_E, K_D, K_F, K_S, N/K_S, the six errors, the
/// verdict of Eq. 3 and, when known, the fidelity.
std::string table1_line(const ShellFiles& shell);

}  // namespace voussoir
