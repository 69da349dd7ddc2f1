// The rpr command: a table of subcommand name -> entry point (as COLMAP's exe/colmap.cc).
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "app/commands.h"
#include "util/allocator.h"
#include "util/float_env.h"

namespace {

struct Command {
  const char* name;
  int (*main)(int, char**);
  const char* help;
};

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"synth", rpr::synth_main,
       "render a synthetic indoor scene in the 7-Scenes (or Cambridge) layout"},
#ifdef RPR_WITH_TRAIN
      {"train", rpr::train_main, "train the Siamese relative pose regressor from a YAML config"},
      {"export", rpr::export_main,
       "write the model alone of a checkpoint (no optimizer state: a third of the size)"},
#endif
#ifdef RPR_WITH_EVAL
      {"eval", rpr::eval_main,
       "evaluate a checkpoint on test x train pairs across overlap thresholds"},
      {"reloc", rpr::reloc_main, "relocalize the test images: retrieval, regression, composition"},
      {"generalize", rpr::generalize_main, "train on one scene, evaluate on every scene"},
      {"score", rpr::score_main,
       "score another method's relative or absolute poses with the overlap-aware protocol"},
#endif
      {"compare", rpr::compare_main, "the protocol card: evaluated runs side by side per tau"},
      {"pairs", rpr::pairs_main,
       "mine pairs by frustum or depth overlap; 'pairs stats|compare|filter|csv' inspect pair "
       "files"},
      {"keys", rpr::keys_main,
       "list the configuration keys (types, defaults, meanings) of every command or section"},
  };
  return table;
}

void print_usage() {
  std::printf(
      "rpr: relative pose regression for camera re-localization\n\n"
      "usage: rpr <command> [options]   (rpr <command> --help for its options)\n\ncommands:\n");
  for (const Command& c : commands()) std::printf("  %-10s %s\n", c.name, c.help);
}

}  // namespace

int main(int argc, char** argv) {
  rpr::retain_freed_memory();  // before the first tensor: see util/allocator.h
  rpr::flush_subnormals();     // before the first thread: see util/float_env.h
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    print_usage();
    return argc < 2 ? 2 : 0;
  }
  for (const Command& c : commands()) {
    if (c.name == std::string(argv[1])) return c.main(argc - 1, argv + 1);
  }
  std::fprintf(stderr, "error: unknown command '%s'\n\n", argv[1]);
  print_usage();
  return 2;
}
