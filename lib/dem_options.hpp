// The contact-model options of the DEM tools (dem-friction, dem-compress), declared once:
// --mu --kn --kt --zeta-n --zeta-t --eta --normal-force --allow-attraction --sliding, read
// back into DemParams (checked).
#pragma once
#include "cli.hpp"
#include "dem.hpp"

namespace sj {

// Declares the options (--mu defaults to mu_default).
Cli& dem_model_options(Cli& cli, const std::string& mu_default = "1");
DemParams dem_model(const Cli& cli);

}  // namespace sj
