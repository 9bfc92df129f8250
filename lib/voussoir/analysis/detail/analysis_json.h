// The JSON form of an Analysis, for analysis_to_json and for run.json. Internal.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "voussoir/analysis/analyze.h"

namespace voussoir::detail {

/// What analysis_to_json writes, as a JSON value.
nlohmann::ordered_json analysis_json(const Analysis& analysis,
                                     const std::vector<std::string>& element_names = {});

}  // namespace voussoir::detail
