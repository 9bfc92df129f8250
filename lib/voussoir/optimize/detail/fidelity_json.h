// The one JSON form of Fidelity: "max_distance_h", "mean_distance_h", "worst_planarity_h",
// "mean_planarity_h" (and, per face, "face_distance_h"). Internal: optimize_mesh.json,
// build.json, run.json and the report write and read it here.
#pragma once

#include <nlohmann/json.hpp>

#include <string_view>

#include "voussoir/optimize/fidelity.h"

namespace voussoir::detail {

/// The four summary numbers, and every face's distance when `per_face`.
nlohmann::ordered_json fidelity_json(const Fidelity& f, bool per_face = false);

/// Reads what fidelity_json wrote (face_distance stays empty without per_face). Throws
/// std::invalid_argument naming the member (as `where`.KEY) when a summary number is missing,
/// not a number or negative.
Fidelity fidelity_from_json(const nlohmann::json& j, std::string_view where = "fidelity");

}  // namespace voussoir::detail
