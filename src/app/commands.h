#pragma once
// The rpr subcommands. Each takes the arguments after the subcommand name (argv[0] is the
// subcommand name), parses its own flags (so each has its own --help) and returns the exit code.

namespace rpr {

int pairs_main(int argc, char** argv);       // rpr pairs [mine | stats | compare | filter | csv]
int synth_main(int argc, char** argv);       // rpr synth: render a synthetic scene
int train_main(int argc, char** argv);       // rpr train: train the Siamese model (RPR_WITH_TRAIN)
int export_main(int argc, char** argv);      // rpr export: the model alone (RPR_WITH_TRAIN)
int eval_main(int argc, char** argv);        // rpr eval: threshold sweep (RPR_WITH_EVAL)
int reloc_main(int argc, char** argv);       // rpr reloc: relocalization (RPR_WITH_EVAL)
int generalize_main(int argc, char** argv);  // rpr generalize: cross-scene (RPR_WITH_EVAL)
int compare_main(int argc, char** argv);     // rpr compare: evaluated runs side by side
int score_main(int argc, char** argv);       // rpr score: other methods' poses (RPR_WITH_EVAL)
int keys_main(int argc, char** argv);  // rpr keys: the configuration keys (app/command_keys.h)

}  // namespace rpr
