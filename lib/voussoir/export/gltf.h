// M′ as binary glTF 2.0 (tinygltf): one node per element, coloured by template, and a second
// scene coloured by each element's worst contact error.
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include "voussoir/export/shell_files.h"

namespace voussoir {

/// An sRGB colour, 8 bits per channel.
using Rgb = std::array<unsigned char, 3>;

/// The colour of template `id`: Paul Tol's colour-blind-safe "muted" palette (9 colours),
/// repeating beyond it.
Rgb template_colour(int id);
/// Number of distinct template colours.
int template_palette_size();

/// The colour of a worst-contact ratio (error / Eq. 3 maximum): eight steps of viridis
/// (colour-blind-safe, ordered by lightness) over [0, 1), and red from 1 (fails Eq. 3).
Rgb error_colour(double ratio);

/// The colour of step k of n (0 <= k < n; an assembly step): viridis from dark (the first) to
/// light (the last), its 8 colours spread evenly: distinct for n <= 8.
Rgb sequential_colour(int k, int n);

/// "#rrggbb".
std::string hex(Rgb colour);

/// Writes the shell as a binary glTF file: scene 0 "by template" (one node per element, its
/// template's mesh and colour, the node matrix its transform), scene 1 "by worst contact
/// error" (the same nodes coloured by error_colour). Node extras hold the element id, template
/// id, the row-major transform and the worst ratio. Flat-shaded triangles in model units;
/// written atomically.
void write_gltf(const ShellFiles& shell, const std::filesystem::path& glb);

}  // namespace voussoir
