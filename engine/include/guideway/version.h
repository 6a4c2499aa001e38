// Engine version and the git commit it was built from; stamped into every cube (provenance).
#pragma once

namespace guideway {
const char* engine_version();
const char* git_commit();
}  // namespace guideway
