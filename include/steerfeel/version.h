#pragma once
// The build's version and where it came from, for --version and run provenance.
// Set at build time: the version from CMake's project(VERSION), the commit and dirty flag from
// git in the source tree (regenerated on every build, rewritten only when they change).

namespace steerfeel {

/// The project version, e.g. "0.1.0" (CMake's PROJECT_VERSION).
const char* VersionString();

/// The short commit the build was made from (`git rev-parse --short HEAD`), or "" when unknown:
/// no git at build time, or the source was not a git checkout (e.g. a tarball).
const char* GitCommit();

/// True when the checkout had changes at build time (`git status --porcelain` not empty, or
/// unreadable). False when clean or when the commit is unknown.
bool GitDirty();

}  // namespace steerfeel
