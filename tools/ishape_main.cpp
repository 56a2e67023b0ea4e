// ishape: the intrinsic shape of a point cloud (see README.md).
#include <csignal>
#include <cstdio>
#include <exception>
#include <new>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "ishape/core/errors.h"
#include "ishape/core/huge_pages.h"

int main(int argc, char** argv) {
  ishape::restart_with_huge_pages(argv);
  // Under a file-size limit (ulimit -f) a write past it then fails with EFBIG and ends in the
  // one-line error of a full disk, instead of the signal killing the process without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  using namespace ishape::cli;
  CLI::App app{"ishape: the intrinsic shape of a point cloud - a closed, manifold boundary "
               "through the points, with no parameters to tune"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ishape 0.1.0");
  const std::vector<Subcommand> commands = {add_reconstruct(app), add_bc0(app), add_inspect(app), add_sample(app),
                                             add_check(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }
  try {
    for (const Subcommand& c : commands)
      if (c.app->parsed()) return c.run();
    return kUsage;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "ishape: error: %s\n", e.what());
    return kUsage;
  } catch (const ishape::InputError& e) {
    std::fprintf(stderr, "ishape: error: %s\n", e.what());
    return kBadInput;
  } catch (const ishape::OutputError& e) {
    std::fprintf(stderr, "ishape: error: %s\n", e.what());
    return kOutputFailed;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "ishape: error: out of memory (reconstruct needs about 2 kB a point; `ishape bc0 "
                 "--memory-limit SIZE` keeps its points and tiles on disk)\n");
    return kOutOfMemory;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ishape: internal error: %s\n", e.what());
    return kInternal;
  }
}
