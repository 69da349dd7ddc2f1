#pragma once
// Where an installed rpr finds what it ships: the configs and the scene-agnostic model.
// `cmake --install build --prefix P` puts the binary at P/bin/rpr and the shipped files under
// P/share/rpr/ (configs/, models/); the Debian package uses P = /usr. A command given a
// relative path such as `models/synth_multiroom.yaml` that does not exist from the working
// directory reads the shipped copy instead, so the documented commands run from anywhere.

#include <string>

namespace rpr {

// The directory of the shipped files, the first that exists of: $RPR_SHARE_DIR;
// <the running executable's directory>/../share/rpr (an installed rpr); the source tree the
// binary was built from (a build tree). Empty when none exists.
std::string share_dir();

// `path` unchanged when it is empty, absolute, or names an existing file or directory from the
// working directory; otherwise share_dir()/path when that exists; otherwise `path` unchanged (so
// that the error a reader gives later names the path as the user typed it).
std::string resolve_shipped_path(const std::string& path);

}  // namespace rpr
