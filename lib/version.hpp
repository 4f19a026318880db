#pragma once
#include <string>

namespace sj {
// "0.2.0": MAJOR.MINOR.PATCH, tagged vMAJOR.MINOR.PATCH in git (the scheme: CHANGELOG.md);
// the git revision the tools were built from ("unknown" outside a checkout).
const char* version_number();
const char* git_revision();
// "0.2.0 (git abc1234)"
std::string version_string();
}  // namespace sj
