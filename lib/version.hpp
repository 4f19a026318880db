#pragma once
#include <string>

namespace sj {
// "0.1.0"; the git revision the tools were built from ("unknown" outside a checkout).
const char* version_number();
const char* git_revision();
// "0.1.0 (git abc1234)"
std::string version_string();
}  // namespace sj
