// The ishape subcommands: each registers itself and its options on the app.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace ishape::cli {

struct Subcommand {
  CLI::App* app;
  std::function<int()> run;
};
Subcommand add_reconstruct(CLI::App& app);
Subcommand add_bc0(CLI::App& app);
Subcommand add_inspect(CLI::App& app);
Subcommand add_sample(CLI::App& app);
Subcommand add_check(CLI::App& app);

}  // namespace ishape::cli
