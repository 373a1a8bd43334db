#pragma once
// ModelParams as JSON: one table of its fields (all but mu, which a campaign
// takes from its mu axis), read and written by campaign specs and scene files.
#include "engine/json_fields.hpp"
#include "engine/model.hpp"

namespace jamfarm {

// kn, kt (default 2/7 kn), gamma_n, gamma_t, dt, with their ranges.
const JsonFields<ModelParams>& model_fields();

}  // namespace jamfarm
