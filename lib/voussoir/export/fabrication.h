// What a workshop needs to make the shell (the paper's Fig. 17 prototypes): per template a
// binary STL and an OBJ, a fabrication sheet (CSV and Markdown) and the placement list.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "voussoir/export/shell_files.h"

namespace voussoir {

/// Lengths in the files: model units, or millimetres at `mm_per_unit` (default: the model is
/// in metres).
struct FabricationUnits {
  bool millimetres = false;   ///< millimetres, not model units
  double mm_per_unit = 1000;  ///< millimetres per model unit
  /// File units per model unit.
  double scale() const { return millimetres ? mm_per_unit : 1.0; }
  /// "mm" or "model units".
  std::string name() const { return millimetres ? "mm" : "model units"; }
};

/// One row of the fabrication sheet.
struct TemplateSheetRow {
  /// The template's number and the elements that use it.
  ///@{
  int id = 0, count = 0;
  ///@}
  /// Bounding box of the template in its canonical frame (caps normal to z).
  ///@{
  Vec3 lo, hi;
  ///@}
  double volume = 0;  ///< in the file units, cubed
  /// For each side face (file order): the interior angle between it and the bottom cap, in
  /// degrees (90 for a face square to the cap).
  std::vector<double> side_angles_deg;
};

/// The sheet rows of the shell's templates, lengths scaled to `units`.
std::vector<TemplateSheetRow> fabrication_sheet(const ShellFiles& shell,
                                                const FabricationUnits& units);

/// Writes into `out`: templates/template_NNN.stl (binary, CGAL's writer) and .obj,
/// fabrication_sheet.csv, fabrication_sheet.md and placements.csv (element, template, the
/// row-major 4 x 4 transform with its translation scaled). Returns the files written.
std::vector<std::filesystem::path> write_fabrication(const ShellFiles& shell,
                                                     const std::filesystem::path& out,
                                                     const FabricationUnits& units);

}  // namespace voussoir
