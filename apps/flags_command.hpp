#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace swarmbuild {

/// `swarmbuild flags COMMAND [--json]`: the flags `command` (a subcommand of `app`) takes, each
/// with its type, default, help and, for a number, the range its check accepts (from the
/// configs' field lists). For tools that build command lines, such as scripts/sweep.sh. Throws
/// Error for an unknown command, naming the ones there are.
int runFlags(const CLI::App& app, const std::string& command, bool json);

}  // namespace swarmbuild
