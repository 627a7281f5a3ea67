// The git commit the `emma` binary was built from, which an evaluation's records carry so that records of
// different builds are never merged into one table.
#pragma once

namespace emma::cli {

// 40 hex digits, "-dirty" appended when tracked files differed from the commit; "unknown" outside git.
const char* build_revision();

}  // namespace emma::cli
